/* A C static library that allocates, linked into test_zero_alloc the way the
 * firmware library is: proves that -Wl,--wrap catches malloc/free calls made
 * from inside a static C library, not only from the test's own objects. */
#include <stdlib.h>

void* dtn_test_alloc_probe(size_t n);
void dtn_test_free_probe(void* p);

void* dtn_test_alloc_probe(size_t n) {
    return malloc(n);
}
void dtn_test_free_probe(void* p) {
    free(p);
}
