// SIGINT and SIGTERM as a request to stop, not a death: the handler only notes
// the signal; the run loops poll stop_requested() and end the run in order
// (log closed with its integrity record, summary marked incomplete).
#pragma once

namespace detune::sil {

void install_stop_handlers();  // SIGINT, SIGTERM; idempotent
int stop_requested();          // the signal received, 0 if none
const char* signal_name(int signal);

}  // namespace detune::sil
