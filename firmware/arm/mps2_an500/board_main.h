/* What the reset handler (startup.c) runs once the board is set up: the image's own main, one
 * per image (boot_main.c: the boot check; pil_main.c: the serial link). Its status ends the
 * emulation through semihosting, if it returns. */
#ifndef DETUNE_BOARD_MAIN_H
#define DETUNE_BOARD_MAIN_H

int dtn_board_main(void);

#endif
