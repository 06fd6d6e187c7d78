/* The CMSDK APB UART of the MPS2 boards (ARM DDI 0479, "Cortex-M System Design Kit"), polled:
 * UART0 at 0x40004000; under qemu-system-arm it is the first -serial (the terminal with
 * -nographic, or a chardev socket). */
#ifndef DETUNE_CMSDK_UART_H
#define DETUNE_CMSDK_UART_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Enables the transmitter and the receiver (the baud divisor is the FPGA's 25 MHz / 115200). */
void dtn_cmsdk_uart_init(void);

/* Writes the bytes of a NUL-terminated string, waiting while the transmit buffer is full. */
void dtn_cmsdk_uart_write(const char *text);

/* Writes `count` bytes, waiting while the transmit buffer is full. */
void dtn_cmsdk_uart_write_bytes(const char *bytes, size_t count);

/* The received byte, if one is waiting (RX buffer full); false at once if none. */
bool dtn_cmsdk_uart_read(char *byte);

#endif
