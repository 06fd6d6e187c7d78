/* Detune firmware — names of the status codes. */
#include "detune/types.h"

const char *dtn_status_name(dtn_status_t status)
{
    switch (status) {
    case DTN_OK:
        return "ok";
    case DTN_ERR_NULL:
        return "null pointer";
    case DTN_ERR_DT:
        return "bad time step";
    case DTN_ERR_NOT_FINITE:
        return "parameter not finite";
    case DTN_ERR_RANGE:
        return "parameter out of range";
    case DTN_ERR_NYQUIST:
        return "corner at or above Nyquist";
    case DTN_ERR_ORDER:
        return "lower bound above upper bound";
    case DTN_ERR_TIME_SCALE:
        return "time-scale separation violated";
    case DTN_ERR_GEOMETRY:
        return "no detuning authority at this heading";
    case DTN_ERR_INPUT:
        return "input rejected";
    }
    return "unknown status";
}
