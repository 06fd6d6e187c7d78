# Sourced by the SIL tests over udpm (two_process_determinism.sh,
# process_faults_two_process.sh): they need a multicast route on loopback; as
# root this adds one, otherwise the test fails: it cannot run what it tests.
if ! ip route show 224.0.0.0/4 2>/dev/null | grep -q "dev lo"; then
  if [ "$(id -u)" = 0 ]; then
    ip route add 224.0.0.0/4 dev lo
  else
    echo "FAIL: no multicast route on loopback and not root to add one (fix: ip route add 224.0.0.0/4 dev lo)"; exit 1
  fi
fi
