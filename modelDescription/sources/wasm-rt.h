/* The runtime interface of a module that wasm2c (wabt 1.0.32) translated to C: what the
 * generated C of a crane-fmu source-code FMU needs, in ISO C99, and nothing else.
 *
 * It replaces wabt's own wasm-rt.h and wasm-rt-impl.c (which use signals, mmap and
 * POSIX's siglongjmp) by crane_rt.c:
 *
 *   - memory: a module instance's linear memory is one block from the C library's
 *     calloc, grown by realloc when the module executes memory.grow (up to
 *     CRANE_RT_MAX_PAGES pages of 64 KiB); no signal, no mmap, no guard page: every
 *     load and store is bounds-checked in the generated code (MEMCHECK, or one check
 *     for a straight run of accesses from one address: the packer's bounds.rs);
 *   - traps (an out-of-bounds access, unreachable, a division by zero, a Rust panic):
 *     longjmp (ISO C setjmp.h) to the FMI shim's call that entered the module, which
 *     returns an error; the trapped instance is never entered again;
 *   - function types for call_indirect: a 64-bit hash of the signature, so that
 *     registering them keeps no table and needs no lock.
 *
 * Every external name is prefixed with the FMU's model identifier (crane_rt_config.h:
 * CRANE_RT_ID), so that several FMUs' sources link into one executable.
 *
 * The bits of the results do not depend on the compiler's flags where C can carry the
 * rule: no contraction of a*b+c into a fused multiply-add (ISO C's FP_CONTRACT pragma,
 * and GCC's own, which ignores the ISO one in its GNU modes), no fast-math (refused),
 * and expressions evaluated in their own type (FLT_EVAL_METHOD 0: refused otherwise,
 * e.g. x87 on 32-bit x86 without -msse2 -mfpmath=sse). */
#ifndef WASM_RT_H_
#define WASM_RT_H_

#include <float.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "crane_rt_config.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__) && !defined(__clang__)
/* GCC ignores (and warns about) the ISO pragma, and contracts in its GNU modes. */
#pragma GCC optimize("fp-contract=off")
#else
#pragma STDC FP_CONTRACT OFF
#endif
#if defined(__FAST_MATH__) || defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "crane-fmu: compile without -ffast-math (or -ffinite-math-only): it changes the results"
#endif
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "crane-fmu: floating-point expressions must be evaluated in their own type (FLT_EVAL_METHOD == 0): on 32-bit x86 compile with -msse2 -mfpmath=sse"
#endif

#define CRANE_RT_PASTE2(a, b) a##b
#define CRANE_RT_PASTE(a, b) CRANE_RT_PASTE2(a, b)
#define CRANE_RT_NAME(name) CRANE_RT_PASTE(CRANE_RT_ID, name)

/* The runtime's and the module's import's external names, under the model identifier. */
#define wasm_rt_trap CRANE_RT_NAME(_wasm_rt_trap)
#define wasm_rt_is_initialized CRANE_RT_NAME(_wasm_rt_is_initialized)
#define wasm_rt_register_func_type CRANE_RT_NAME(_wasm_rt_register_func_type)
#define wasm_rt_allocate_memory CRANE_RT_NAME(_wasm_rt_allocate_memory)
#define wasm_rt_grow_memory CRANE_RT_NAME(_wasm_rt_grow_memory)
#define wasm_rt_free_memory CRANE_RT_NAME(_wasm_rt_free_memory)
#define wasm_rt_allocate_funcref_table CRANE_RT_NAME(_wasm_rt_allocate_funcref_table)
#define wasm_rt_free_funcref_table CRANE_RT_NAME(_wasm_rt_free_funcref_table)
#define crane_rt_enter CRANE_RT_NAME(_crane_rt_enter)
#define crane_rt_leave CRANE_RT_NAME(_crane_rt_leave)
#define crane_rt_trap_message CRANE_RT_NAME(_crane_rt_trap_message)
#define Z_craneZ_log CRANE_RT_NAME(_crane_log)
#define Z_craneZ_panic CRANE_RT_NAME(_crane_panic)

/* No guard pages and no signal handler: bounds are checked by the generated code. */
#define WASM_RT_MEMCHECK_SIGNAL_HANDLER 0
/* The call depth is not counted (a counter would be one global shared by every thread
 * and cost an increment per call): the shipped Rust has no unbounded recursion, and
 * its own stack lives in the linear memory, where an overflow traps as out of bounds. */
#define WASM_RT_USE_STACK_DEPTH_COUNT 0

#ifndef CRANE_RT_MAX_PAGES
/* 64 MiB of linear memory at most (the FMUs use about 1.2 MiB). */
#define CRANE_RT_MAX_PAGES 1024
#endif

#if defined(__GNUC__) || defined(__clang__)
#define LIKELY(x) __builtin_expect(!!(x), 1)
#define UNLIKELY(x) __builtin_expect(!!(x), 0)
#define WASM_RT_NO_RETURN __attribute__((noreturn))
#elif defined(_MSC_VER)
#define LIKELY(x) (x)
#define UNLIKELY(x) (x)
#define WASM_RT_NO_RETURN __declspec(noreturn)
#else
#define LIKELY(x) (x)
#define UNLIKELY(x) (x)
#define WASM_RT_NO_RETURN
#endif
#define wasm_rt_memcpy memcpy

typedef enum {
  WASM_RT_TRAP_NONE,
  WASM_RT_TRAP_OOB,
  WASM_RT_TRAP_INT_OVERFLOW,
  WASM_RT_TRAP_DIV_BY_ZERO,
  WASM_RT_TRAP_INVALID_CONVERSION,
  WASM_RT_TRAP_UNREACHABLE,
  WASM_RT_TRAP_CALL_INDIRECT,
  WASM_RT_TRAP_UNCAUGHT_EXCEPTION,
  WASM_RT_TRAP_EXHAUSTION
} wasm_rt_trap_t;

typedef enum {
  WASM_RT_I32,
  WASM_RT_I64,
  WASM_RT_F32,
  WASM_RT_F64,
  WASM_RT_FUNCREF,
  WASM_RT_EXTERNREF
} wasm_rt_type_t;

typedef void (*wasm_rt_function_ptr_t)(void);

typedef struct {
  uint32_t func_type;
  wasm_rt_function_ptr_t func;
  void* module_instance;
} wasm_rt_funcref_t;

typedef void* wasm_rt_externref_t;

typedef struct {
  uint8_t* data;
  uint32_t pages, max_pages;
  uint32_t size;
} wasm_rt_memory_t;

typedef struct {
  wasm_rt_funcref_t* data;
  uint32_t max_size;
  uint32_t size;
} wasm_rt_funcref_table_t;

typedef struct {
  wasm_rt_externref_t* data;
  uint32_t max_size;
  uint32_t size;
} wasm_rt_externref_table_t;

static const wasm_rt_funcref_t wasm_rt_funcref_null_value = {0, NULL, NULL};
static const wasm_rt_externref_t wasm_rt_externref_null_value = NULL;

/* Always 1: this runtime needs no initialisation. */
int wasm_rt_is_initialized(void);
/* Never returns: jumps to the innermost crane_rt_enter of this thread. */
WASM_RT_NO_RETURN void wasm_rt_trap(wasm_rt_trap_t trap);
/* An identifier of the signature (params, results, then their wasm_rt_type_t). */
uint32_t wasm_rt_register_func_type(uint32_t params, uint32_t results, ...);
/* Traps (EXHAUSTION) when calloc fails. */
void wasm_rt_allocate_memory(wasm_rt_memory_t* memory, uint32_t initial_pages, uint32_t max_pages);
/* The old number of pages, or 0xFFFFFFFF when the memory cannot grow by delta. */
uint32_t wasm_rt_grow_memory(wasm_rt_memory_t* memory, uint32_t delta);
void wasm_rt_free_memory(wasm_rt_memory_t* memory);
void wasm_rt_allocate_funcref_table(wasm_rt_funcref_table_t* table, uint32_t elements, uint32_t max_elements);
void wasm_rt_free_funcref_table(wasm_rt_funcref_table_t* table);

/* Where a trap lands. The shim's call into the module does
 *     crane_rt_enter(&target);
 *     if (setjmp(target.jump) != 0) { the module trapped: target.trap says how }
 *     ... calls into the module ...
 *     crane_rt_leave(&target);
 * (a trap leaves the target itself before it jumps). */
typedef struct crane_rt_target {
  jmp_buf jump;
  wasm_rt_trap_t trap;
  struct crane_rt_target* outer;
} crane_rt_target;

/* Makes `target` this thread's innermost trap target. */
void crane_rt_enter(crane_rt_target* target);
/* Restores the trap target that was current before `target`. */
void crane_rt_leave(crane_rt_target* target);
/* What a trap means, for the log. */
const char* crane_rt_trap_message(wasm_rt_trap_t trap);

#ifdef __cplusplus
}
#endif

#endif /* WASM_RT_H_ */
