/* The boot-check image's main (board_main.h): the boot check's report on UART0. */
#include "board_main.h"
#include "boot_check.h"
#include "cmsdk_uart.h"

static void report_line(const char *line)
{
    dtn_cmsdk_uart_write(line);
}

int dtn_board_main(void)
{
    return dtn_boot_check(report_line);
}
