# Sourced by the SIL tests over udpm (two_process_determinism.sh,
# process_faults_two_process.sh): they need a multicast route on loopback; as
# root this adds one, otherwise the test skips (exit 77).
if ! ip route show 224.0.0.0/4 2>/dev/null | grep -q "dev lo"; then
  if [ "$(id -u)" = 0 ]; then
    ip route add 224.0.0.0/4 dev lo
  else
    echo "SKIP: no multicast route and not root (fix: ip route add 224.0.0.0/4 dev lo)"; exit 77
  fi
fi
