/* SPDX-License-Identifier: BSD-2-Clause */
/* STM32F405: JSON lines on USART1 (TX on PA9), polled; semihosting only to
 * end a QEMU run. Register addresses and bits: RM0090 (the reference
 * manual), its chapters on RCC (STM32F405xx), GPIO and USART.
 *
 * The core runs on the reset clock, the 16 MHz internal RC oscillator (HSI):
 * QEMU models no RCC (it clocks the core at 168 MHz whatever is written), so a
 * PLL set-up could not be tested here; docs/embedded.md gives the one for
 * 168 MHz and the flash wait states it needs on the part. */
#include "board_port.h"

#include <stdint.h>

#include "semihost.h"

#define REG(address) (*(volatile uint32_t*)(address))

enum {
  kRccAhb1Enr = 0x40023830u, /* bit 0: GPIOA clock */
  kRccApb2Enr = 0x40023844u, /* bit 4: USART1 clock */
  kGpioAModer = 0x40020000u,
  kGpioAAfrh = 0x40020024u,
  kUsart1Sr = 0x40011000u,
  kUsart1Dr = 0x40011004u,
  kUsart1Brr = 0x40011008u,
  kUsart1Cr1 = 0x4001100Cu
};
enum { kSrTc = 1u << 6, kSrTxe = 1u << 7, kCr1Te = 1u << 3, kCr1Ue = 1u << 13 };

/* 115200 baud from the 16 MHz HSI with 16x oversampling: USARTDIV =
 * 16e6 / (16 * 115200) = 8.68, mantissa 8, fraction 11/16 (0.08% fast). */
enum { kBrr115200AtHsi = (8u << 4) | 11u };

void board_port_init(void) {
  REG(kRccAhb1Enr) |= 1u << 0;
  REG(kRccApb2Enr) |= 1u << 4;
  __asm__ volatile("dsb" ::: "memory"); /* the clocks run before the first access */
  /* PA9: alternate function 7, USART1_TX. */
  REG(kGpioAModer) = (REG(kGpioAModer) & ~(3u << 18)) | (2u << 18);
  REG(kGpioAAfrh) = (REG(kGpioAAfrh) & ~(0xFu << 4)) | (7u << 4);
  REG(kUsart1Brr) = kBrr115200AtHsi;
  REG(kUsart1Cr1) = kCr1Ue | kCr1Te; /* 8 data bits, no parity, transmitter on */
}

void board_port_write(const char* text, size_t length) {
  for (size_t i = 0; i < length; ++i) {
    while ((REG(kUsart1Sr) & kSrTxe) == 0) {
    }
    REG(kUsart1Dr) = (uint8_t)text[i];
  }
}

void board_port_exit(int status) {
  while ((REG(kUsart1Sr) & kSrTc) == 0) { /* the last byte leaves the pin */
  }
  semihost_exit(status);
}
