/* CMSDK APB UART0 of the MPS2 AN500 (cmsdk_uart.h). */
#include "cmsdk_uart.h"

#define UART0_BASE    0x40004000u
#define UART_DATA     (*(volatile uint32_t *)(UART0_BASE + 0x000u))
#define UART_STATE    (*(volatile uint32_t *)(UART0_BASE + 0x004u))
#define UART_CTRL     (*(volatile uint32_t *)(UART0_BASE + 0x008u))
#define UART_INTCLEAR (*(volatile uint32_t *)(UART0_BASE + 0x00Cu)) /* write 1s: clear */
#define UART_BAUDDIV  (*(volatile uint32_t *)(UART0_BASE + 0x010u))
#define NVIC_ISER0    (*(volatile uint32_t *)0xE000E100u)
#define NVIC_ISPR0    (*(volatile uint32_t *)0xE000E200u) /* write 1s: set pending */
#define UART0_RX_IRQ  0u

#define STATE_TX_FULL  0x1u
#define STATE_RX_FULL  0x2u
#define CTRL_TX_ENABLE 0x1u
#define CTRL_RX_ENABLE 0x2u
#define CTRL_RX_IRQ    0x8u
#define INT_RX         0x2u

/* The receive ring: the interrupt writes head, the main loop tail (each a free-running count,
 * one writer each, 32-bit accesses: no lock on a single core); `paused` is set by the interrupt
 * (ring full, its interrupt disabled) and cleared by the main loop once it has freed space.
 * With pil_main.c's statics, the board's only mutable memory (check_map.py's allow-list). */
typedef struct {
    uint8_t bytes[DTN_CMSDK_UART_RX_RING];
    uint32_t head;
    uint32_t tail;
    bool paused;
    bool by_interrupt;
} dtn_uart_rx_ring_t;

static volatile dtn_uart_rx_ring_t rx_ring;

void dtn_cmsdk_uart_init(void)
{
    UART_BAUDDIV = 25000000u / 115200u;
    UART_CTRL = CTRL_TX_ENABLE | CTRL_RX_ENABLE;
}

bool dtn_cmsdk_uart_try_write(char c)
{
    if ((UART_STATE & STATE_TX_FULL) != 0u) {
        return false;
    }
    UART_DATA = (uint32_t)(unsigned char)c;
    return true;
}

static void write_byte(char c)
{
    while (!dtn_cmsdk_uart_try_write(c)) {
    }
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

void dtn_cmsdk_uart_receive_by_interrupt(void)
{
    rx_ring.by_interrupt = true;
    UART_CTRL = CTRL_TX_ENABLE | CTRL_RX_ENABLE | CTRL_RX_IRQ;
    NVIC_ISER0 = 1u << UART0_RX_IRQ;
}

/* Clear first, then drain: a byte arriving after the drain raises the interrupt again, so none
 * is left waiting in the data register with no interrupt to fetch it. A full ring is
 * back-pressure, not a loss: the byte stays in the data register (qemu's chardev holds the rest
 * while the register is full), the interrupt is disabled, and dtn_cmsdk_uart_read resumes it. */
void dtn_cmsdk_uart0_rx_isr(void)
{
    UART_INTCLEAR = INT_RX;
    while ((UART_STATE & STATE_RX_FULL) != 0u) {
        const uint32_t head = rx_ring.head;
        if (head - rx_ring.tail >= DTN_CMSDK_UART_RX_RING) {
            rx_ring.paused = true;
            UART_CTRL = CTRL_TX_ENABLE | CTRL_RX_ENABLE;
            return;
        }
        rx_ring.bytes[head % DTN_CMSDK_UART_RX_RING] = (uint8_t)(UART_DATA & 0xFFu);
        rx_ring.head = head + 1u;
    }
}

/* Space again: the interrupt back on, and pended, so that the byte held in the data register
 * (whose interrupt was cleared before the ring filled) is fetched. */
static void resume_receive(void)
{
    rx_ring.paused = false;
    UART_CTRL = CTRL_TX_ENABLE | CTRL_RX_ENABLE | CTRL_RX_IRQ;
    NVIC_ISPR0 = 1u << UART0_RX_IRQ;
}

bool dtn_cmsdk_uart_read(char *byte)
{
    if (!rx_ring.by_interrupt) {
        if ((UART_STATE & STATE_RX_FULL) == 0u) {
            return false;
        }
        *byte = (char)(UART_DATA & 0xFFu);
        return true;
    }
    const uint32_t tail = rx_ring.tail;
    if (tail == rx_ring.head) {
        return false;
    }
    *byte = (char)rx_ring.bytes[tail % DTN_CMSDK_UART_RX_RING];
    rx_ring.tail = tail + 1u;
    if (rx_ring.paused) {
        resume_receive();
    }
    return true;
}

/* Interrupts masked around the test, so that a byte arriving between it and the WFI still wakes
 * the processor (a pending interrupt ends WFI even while masked); taken once unmasked. */
void dtn_cmsdk_uart_wait(void)
{
    __asm__ volatile("cpsid i" : : : "memory");
    if (rx_ring.by_interrupt && rx_ring.tail == rx_ring.head) {
        __asm__ volatile("dsb\n\twfi" : : : "memory");
    }
    __asm__ volatile("cpsie i\n\tisb" : : : "memory");
}
