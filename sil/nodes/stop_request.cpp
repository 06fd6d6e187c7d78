#include "nodes/stop_request.hpp"

#include <csignal>

namespace detune::sil {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;  // the one thing a signal handler may write

extern "C" void note_stop_signal(int signal) {
    g_stop_signal = signal;
}

}  // namespace

void install_stop_handlers() {
    struct sigaction action {};
    action.sa_handler = note_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: a blocking poll returns at once with EINTR
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

int stop_requested() {
    return static_cast<int>(g_stop_signal);
}

const char* signal_name(int signal) {
    switch (signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        default:
            return "a signal";
    }
}

}  // namespace detune::sil
