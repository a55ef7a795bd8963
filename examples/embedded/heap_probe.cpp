// A deliberately bad image: it uses the heap. check_image.cmake must refuse it (the test
// spart_image_check_finds_the_heap expects that failure), which shows the check can fail.
#include <cstdlib>

extern "C" void* _sbrk(int) { return nullptr; }  // newlib's malloc needs it; never called here

extern "C" int controller_main() {
  void* volatile p = std::malloc(16);
  std::free(p);
  return 0;
}
