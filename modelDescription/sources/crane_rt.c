/* The runtime of a crane-fmu source-code FMU's module (wasm-rt.h says what and why), in
 * ISO C99. The one piece of state it shares between calls is each thread's innermost
 * trap target: thread-local where the compiler has thread-local storage (C11, GCC,
 * Clang, MSVC); elsewhere, one per program, and each FMU's instances must then be
 * called from one thread at a time. */
#include <stdarg.h>

#include "wasm-rt.h"

#if (defined(__GNUC__) || defined(__clang__)) && !defined(_WIN32)
/* One word of static TLS: initial-exec, no __tls_get_addr call on every entry of a
 * shared library (the loader's surplus holds it). */
#define CRANE_RT_THREAD_LOCAL __thread __attribute__((tls_model("initial-exec")))
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L && !defined(__STDC_NO_THREADS__)
#define CRANE_RT_THREAD_LOCAL _Thread_local
#elif defined(_MSC_VER)
#define CRANE_RT_THREAD_LOCAL __declspec(thread)
#else
#define CRANE_RT_THREAD_LOCAL
#endif

#define CRANE_RT_PAGE 65536u

static CRANE_RT_THREAD_LOCAL crane_rt_target* crane_rt_current = NULL;

void crane_rt_enter(crane_rt_target* target) {
  target->trap = WASM_RT_TRAP_NONE;
  target->outer = crane_rt_current;
  crane_rt_current = target;
}

void crane_rt_leave(crane_rt_target* target) {
  crane_rt_current = target->outer;
}

void wasm_rt_trap(wasm_rt_trap_t trap) {
  crane_rt_target* target = crane_rt_current;
  if (target == NULL) {
    /* Only the shim enters the module, always with a target: unreachable. */
    abort();
  }
  target->trap = trap;
  crane_rt_current = target->outer;
  longjmp(target->jump, 1);
}

const char* crane_rt_trap_message(wasm_rt_trap_t trap) {
  switch (trap) {
    case WASM_RT_TRAP_OOB:
      return "out-of-bounds memory access";
    case WASM_RT_TRAP_INT_OVERFLOW:
      return "integer overflow";
    case WASM_RT_TRAP_DIV_BY_ZERO:
      return "integer division by zero";
    case WASM_RT_TRAP_INVALID_CONVERSION:
      return "invalid conversion to integer";
    case WASM_RT_TRAP_UNREACHABLE:
      return "unreachable executed (a panic)";
    case WASM_RT_TRAP_CALL_INDIRECT:
      return "invalid indirect call";
    case WASM_RT_TRAP_EXHAUSTION:
      return "out of memory";
    default:
      return "trap";
  }
}

int wasm_rt_is_initialized(void) {
  return 1;
}

/* FNV-1a over (params, results, types...), 32 bits: the generated code compares these
 * for call_indirect. The module's 41 signatures are checked distinct by the packer. */
uint32_t wasm_rt_register_func_type(uint32_t params, uint32_t results, ...) {
  uint32_t hash = 2166136261u;
  uint32_t i;
  va_list types;
  hash = (hash ^ params) * 16777619u;
  hash = (hash ^ results) * 16777619u;
  va_start(types, results);
  for (i = 0; i < params + results; i++) {
    hash = (hash ^ (uint32_t)va_arg(types, int)) * 16777619u;
  }
  va_end(types);
  return hash;
}

void wasm_rt_allocate_memory(wasm_rt_memory_t* memory, uint32_t initial_pages, uint32_t max_pages) {
  memory->data = NULL;
  memory->pages = 0;
  memory->size = 0;
  memory->max_pages = max_pages < CRANE_RT_MAX_PAGES ? max_pages : CRANE_RT_MAX_PAGES;
  if (initial_pages > memory->max_pages) {
    wasm_rt_trap(WASM_RT_TRAP_EXHAUSTION);
  }
  memory->data = (uint8_t*)calloc(initial_pages == 0 ? 1 : initial_pages, CRANE_RT_PAGE);
  if (memory->data == NULL) {
    wasm_rt_trap(WASM_RT_TRAP_EXHAUSTION);
  }
  memory->pages = initial_pages;
  memory->size = initial_pages * CRANE_RT_PAGE;
}

uint32_t wasm_rt_grow_memory(wasm_rt_memory_t* memory, uint32_t delta) {
  uint32_t old = memory->pages;
  uint8_t* data;
  if (delta == 0) {
    return old;
  }
  if (delta > memory->max_pages - old) {
    return 0xFFFFFFFFu;
  }
  data = (uint8_t*)realloc(memory->data, (size_t)(old + delta) * CRANE_RT_PAGE);
  if (data == NULL) {
    return 0xFFFFFFFFu;
  }
  memset(data + (size_t)old * CRANE_RT_PAGE, 0, (size_t)delta * CRANE_RT_PAGE);
  memory->data = data;
  memory->pages = old + delta;
  memory->size = memory->pages * CRANE_RT_PAGE;
  return old;
}

void wasm_rt_free_memory(wasm_rt_memory_t* memory) {
  free(memory->data);
  memory->data = NULL;
  memory->pages = 0;
  memory->size = 0;
}

void wasm_rt_allocate_funcref_table(wasm_rt_funcref_table_t* table, uint32_t elements, uint32_t max_elements) {
  table->size = 0;
  table->max_size = max_elements;
  table->data = (wasm_rt_funcref_t*)calloc(elements == 0 ? 1 : elements, sizeof(wasm_rt_funcref_t));
  if (table->data == NULL) {
    wasm_rt_trap(WASM_RT_TRAP_EXHAUSTION);
  }
  table->size = elements;
}

void wasm_rt_free_funcref_table(wasm_rt_funcref_table_t* table) {
  free(table->data);
  table->data = NULL;
  table->size = 0;
}
