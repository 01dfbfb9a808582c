// SPDX-License-Identifier: BSD-2-Clause
// The image has no heap, and the link proves it. Every allocator in the
// toolchain (malloc and friends in newlib, operator new in libstdc++, which
// calls malloc) gets its memory from _sbrk. The images link with
// -Wl,--wrap=_sbrk, so each reference to _sbrk resolves to __wrap__sbrk below,
// which refers to a symbol that exists nowhere. With --gc-sections the
// reference only counts if something reachable allocates, and then the link
// fails with:
//   undefined reference to `sailopt_heap_is_forbidden_on_target'
// The image's .map file ("Archive member included to satisfy reference by
// file") shows who pulled in the allocator. heap_canary proves this fires.

extern "C" {
extern char sailopt_heap_is_forbidden_on_target[];

void* __wrap__sbrk(int) { return sailopt_heap_is_forbidden_on_target; }
}
