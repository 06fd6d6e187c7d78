/* CMSDK APB UART0 of the MPS2 AN500, polled (cmsdk_uart.h). */
#include "cmsdk_uart.h"

#define UART0_BASE   0x40004000u
#define UART_DATA    (*(volatile uint32_t *)(UART0_BASE + 0x000u))
#define UART_STATE   (*(volatile uint32_t *)(UART0_BASE + 0x004u))
#define UART_CTRL    (*(volatile uint32_t *)(UART0_BASE + 0x008u))
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x010u))

#define STATE_TX_FULL  0x1u
#define STATE_RX_FULL  0x2u
#define CTRL_TX_ENABLE 0x1u
#define CTRL_RX_ENABLE 0x2u

void dtn_cmsdk_uart_init(void)
{
    UART_BAUDDIV = 25000000u / 115200u;
    UART_CTRL = CTRL_TX_ENABLE | CTRL_RX_ENABLE;
}

static void write_byte(char c)
{
    while ((UART_STATE & STATE_TX_FULL) != 0u) {
    }
    UART_DATA = (uint32_t)(unsigned char)c;
}

void dtn_cmsdk_uart_write(const char *text)
{
    for (const char *c = text; *c != '\0'; ++c) {
        write_byte(*c);
    }
}

void dtn_cmsdk_uart_write_bytes(const char *bytes, size_t count)
{
    for (size_t i = 0u; i < count; ++i) {
        write_byte(bytes[i]);
    }
}

bool dtn_cmsdk_uart_read(char *byte)
{
    if ((UART_STATE & STATE_RX_FULL) == 0u) {
        return false;
    }
    *byte = (char)(UART_DATA & 0xFFu);
    return true;
}
