/* Prints the configuration block's field table (firmware/src/link/config_fields.h)
 * as this compiler lays it out, one row a line: "<kind> <offset> <element size>
 * <count> <path>" (an array row's path names its first element).
 * link_config_table_check.py compares it with clang's record layout of
 * dtn_link_config_t. */
#include <stddef.h>
#include <stdio.h>

#include "detune/link_config.h"

#include "../../firmware/src/link/config_fields.h"

static const dtn_link_config_t probe;

#define PRINT_ROW(kind, path, count)                                                                                  \
    printf("%s %zu %zu %zu %s\n", kind, offsetof(dtn_link_config_t, path), sizeof((&probe.path)[0]), (size_t)(count), \
           #path);
#define PRINT_REAL(path, count) PRINT_ROW("REAL", path, count)
#define PRINT_ENUM(path, count, type, last) PRINT_ROW("ENUM", path, count)
#define PRINT_I32(path, count) PRINT_ROW("I32", path, count)
#define PRINT_U32(path, count) PRINT_ROW("U32", path, count)
#define PRINT_BOOL(path, count) PRINT_ROW("BOOL", path, count)

int main(void) {
    DTN_LINK_CONFIG_FIELDS(PRINT_REAL, PRINT_ENUM, PRINT_I32, PRINT_U32, PRINT_BOOL)
    return 0;
}
