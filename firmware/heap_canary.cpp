// SPDX-License-Identifier: BSD-2-Clause
// Must NOT link: the positive control for the heap ban (no_heap.cpp). The
// firmware_heap_ban test builds it and expects the ban's linker error.
#include <cstdlib>

int main() {
  void* block = std::malloc(16);
  int* object = new int(7);
  const int result = (block != nullptr) + *object;
  delete object;
  std::free(block);
  return result;
}
