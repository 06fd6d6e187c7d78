// A rogue sender on the 61162-450 groups, for the nmea450 attack suite
// (nmea450_attack_suite.sh): what anyone on a ship's bridge network can send
// knowing nothing but the groups. 61162-450 has no authentication, so a sender
// that forges a whitelisted SFI *and* a plausible next n: (or is first to speak
// for a source: its first n: is taken as it comes) is beyond any listener check;
// these are the attacks the listener checks must stop.
//
//   nmea_rogue MODE SECONDS [PORT_BASE]
//   MODE: sfi      sensor and command sentences from SFIs that are not this ship's
//                  (HE0002 heading, RI0002 rudder, VW0002 speed, II0002 HTC, XX0001 SSP)
//         replay   every datagram heard on the sensor and command groups, sent once more
//                  (the genuine sources' n: again)
//         checksum genuine SFIs with a bad TAG checksum, datagrams without the UdPbC
//                  header, a sentence with a bad checksum (from a foreign SFI)
//         flood    2,000 datagrams a second of a foreign SFI over the six groups
#include "nmea450/datagram.hpp"
#include "nmea450/multicast_socket.hpp"

#include <chrono>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace n450 = detune::sil::nmea450;
using Clock = std::chrono::steady_clock;

std::string datagram(const std::string& source, uint32_t n, const std::string& sentence) {
    n450::Datagram d;
    d.add_line(source, "", n, 0, sentence);
    return d.bytes();
}

struct Rogue {
    uint16_t base;
    std::vector<std::unique_ptr<n450::MulticastSocket>> senders, listeners;
    uint32_t n = 0;

    explicit Rogue(uint16_t b) : base(b) {
        for (int g = 0; g < n450::kGroups; ++g)
            senders.push_back(std::make_unique<n450::MulticastSocket>(static_cast<n450::Group>(g),
                                                                      n450::MulticastSocket::Role::Sender, base));
    }
    void send(n450::Group g, const std::string& bytes) { senders[static_cast<size_t>(g)]->send(bytes); }

    void foreign_sources() {
        send(n450::Group::Satd, datagram("HE0002", n++, "$HEHDT,270.0,T*2A\r\n"));
        send(n450::Group::Misc, datagram("RI0002", n++, "$RIRSA,-30.0,A,,*2A\r\n"));
        send(n450::Group::Navd, datagram("VW0002", n++, "$VWVBW,-5.00,,A,,,V*63\r\n"));
        send(n450::Group::Navd, datagram("II0002", n++, "$IIHTC,V,35.0,L,R,,35.0,,,,,,,T,A*02\r\n"));
        send(n450::Group::Prop, datagram("XX0001", n++, "$PDTN,SSP,0,-60.0,A*1A\r\n"));
    }

    // Each refused before its source's n: is looked at: a forged genuine SFI with a line that
    // passed the TAG check would be taken as that source's first n: (see the header).
    void bad_checksums() {
        std::string heading = datagram("HE0001", n++, "$HEHDT,270.0,T*2A\r\n");
        heading[heading.find('*') + 1] ^= 1;  // the TAG block's checksum
        send(n450::Group::Satd, heading);
        std::string htc = datagram("II0001", n++, "$IIHTC,V,35.0,L,R,,35.0,,,,,,,T,A*02\r\n");
        htc[htc.find('*') + 1] ^= 1;
        send(n450::Group::Navd, htc);
        send(n450::Group::Navd,
             "UdPbX" + datagram("GP0001", n++, "$GPVTG,45.0,T,,M,10.00,N,18.52,K,A*33\r\n").substr(5));
        send(n450::Group::Prop, datagram("ER0002", n++, "$ERRPM,S,0,85.2,,A*48\r\n"));  // sentence checksum wrong (47)
    }

    // Each datagram heard once, sent again (its n: again).
    std::set<std::string> sent;
    void replay_heard() {
        std::string d;
        for (auto& l : listeners)
            while (l->receive(d, 0))
                if (sent.insert(d).second) send(l->group(), d);
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::cerr << "usage: nmea_rogue sfi|replay|checksum|flood SECONDS [PORT_BASE]\n";
        return 2;
    }
    const std::string mode = argv[1];
    const double seconds = std::stod(argv[2]);
    const auto base = static_cast<uint16_t>(argc > 3 ? std::stoi(argv[3]) : n450::kStandardPortBase);
    Rogue rogue(base);
    if (mode == "replay")
        for (n450::Group g :
             {n450::Group::Misc, n450::Group::Satd, n450::Group::Navd, n450::Group::Prop, n450::Group::Usr1})
            rogue.listeners.push_back(
                std::make_unique<n450::MulticastSocket>(g, n450::MulticastSocket::Role::Listener, base));
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    int64_t sent = 0;
    while (Clock::now() < end) {
        if (mode == "sfi") {
            rogue.foreign_sources();
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        } else if (mode == "checksum") {
            rogue.bad_checksums();
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        } else if (mode == "replay") {
            rogue.replay_heard();
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        } else if (mode == "flood") {
            for (int g = 0; g < n450::kGroups; ++g)
                rogue.send(static_cast<n450::Group>(g), datagram("ZZ0001", rogue.n++, "$ZZTXT,01,01,00,FLOOD*16\r\n"));
            std::this_thread::sleep_for(std::chrono::microseconds(3000));
        } else {
            std::cerr << "nmea_rogue: unknown mode '" << mode << "'\n";
            return 2;
        }
        ++sent;
    }
    std::cout << "nmea_rogue " << mode << ": " << sent << " rounds\n";
    return 0;
}
