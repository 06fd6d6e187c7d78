/* The CMSDK APB UART of the MPS2 boards (ARM DDI 0479, "Cortex-M System Design Kit"): UART0 at
 * 0x40004000; under qemu-system-arm it is the first -serial (the terminal with -nographic, or a
 * chardev socket). Transmit is polled. Receive is polled, or, once
 * dtn_cmsdk_uart_receive_by_interrupt() is called, by UART0's receive interrupt (the AN500's
 * IRQ 0) into a ring of DTN_CMSDK_UART_RX_RING bytes, so that the processor can sleep (WFI)
 * until a byte comes: the emulator then idles instead of spinning on the status register, and
 * hands over the bytes several times faster (docs/pil.md, "Cost"). A full ring is
 * back-pressure: the receive interrupt is disabled with the byte left in the data register until
 * the main loop has read from the ring, so no byte is lost under qemu (its chardev delivers the
 * next byte only once the register is read). On a real UART without flow control the sender
 * would then overrun the register (STATE bit 3); this image has no such sender. */
#ifndef DETUNE_CMSDK_UART_H
#define DETUNE_CMSDK_UART_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Bytes, a power of two: four times a lockstep cycle's input. A build may give a smaller one (the
 * PIL test's 16-byte image, which fills it and so exercises the back-pressure). */
#ifndef DTN_CMSDK_UART_RX_RING
#define DTN_CMSDK_UART_RX_RING 4096u
#endif

/* Enables the transmitter and the receiver (the baud divisor is the FPGA's 25 MHz / 115200). */
void dtn_cmsdk_uart_init(void);

/* Writes c if the transmit buffer has room; false (nothing written) if it is full. */
bool dtn_cmsdk_uart_try_write(char c);

/* Writes the bytes of a NUL-terminated string, waiting while the transmit buffer is full. */
void dtn_cmsdk_uart_write(const char *text);

/* Writes `count` bytes, waiting while the transmit buffer is full. */
void dtn_cmsdk_uart_write_bytes(const char *bytes, size_t count);

/* From now on receive into the ring, by interrupt. */
void dtn_cmsdk_uart_receive_by_interrupt(void);

/* The next received byte, if one is waiting (from the ring, or polled); false at once if none. */
bool dtn_cmsdk_uart_read(char *byte);

/* Sleeps (WFI) until a byte is in the ring, or returns at once if one is (interrupt mode). */
void dtn_cmsdk_uart_wait(void);

/* UART0's receive interrupt (the vector table's IRQ 0). */
void dtn_cmsdk_uart0_rx_isr(void);

#endif
