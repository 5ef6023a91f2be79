/*
 * Allocation counter for the loop thread (linked into irb140-rt-alloccheck only): malloc and
 * friends are interposed; once the loop thread calls rt_alloc_count_arm() after its real-time
 * setup, every allocator call it makes is counted. The executable prints the count at exit,
 * and a ctest run asserts that it is 0 (docs/performance.md, "no allocation in the loop").
 */
#include <stddef.h>
#include <stdio.h>

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);
extern void *__libc_memalign(size_t alignment, size_t size);
extern void __libc_free(void *p);

static __thread int armed;
static long counted; /* written by the loop thread only, read after it joined */

void rt_alloc_count_arm(void) { armed = 1; }
long rt_alloc_count_get(void) { return counted; }

void *malloc(size_t size)
{
    if (armed) ++counted;
    return __libc_malloc(size);
}
void *calloc(size_t n, size_t size)
{
    if (armed) ++counted;
    return __libc_calloc(n, size);
}
void *realloc(void *p, size_t size)
{
    if (armed) ++counted;
    return __libc_realloc(p, size);
}
void *aligned_alloc(size_t alignment, size_t size)
{
    if (armed) ++counted;
    return __libc_memalign(alignment, size);
}
int posix_memalign(void **out, size_t alignment, size_t size)
{
    if (armed) ++counted;
    *out = __libc_memalign(alignment, size);
    return *out ? 0 : 12;
}
void free(void *p)
{
    if (armed && p) ++counted;
    __libc_free(p);
}
