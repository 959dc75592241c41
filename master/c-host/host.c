/* A small C host of the shipped FMU libraries, as a user's C tool chain calls them: dlopen,
 * the standards' own headers, no importer in between:
 *
 *   host time [--rounds R] [--steps N] -- LABEL DIR [ASSIGN...] [-- LABEL DIR [ASSIGN...]]...
 *       Each configuration is a build (DIR holds the unpacked FMI 2.0 fmu_plant/ and
 *       fmu_controller/) with parameters set (ASSIGN below). The closed loop (nominal
 *       crane, Gauss-Seidel, 1 ms) is run once with the first configuration and recorded;
 *       then, R rounds, configurations alternating within each round, each FMU replays its
 *       side of that record: set its inputs, fmi2DoStep, get its outputs, N times, timed as
 *       a whole. The plant is also compared with a plain C RK4 of the same crane
 *       (master/c-host/crane_rk4.c) in the same rounds. Prints the median ns per step of
 *       each and the ratios to the first configuration.
 *
 *   host count CALL FMU [--steps N] DIR [ASSIGN...]
 *       Replays N steps of the recorded closed loop into FMU (plant | controller) and lets
 *       callgrind collect instructions only inside CALL (fmi2DoStep | fmi3DoStep |
 *       fmi2GetDerivatives): run it under valgrind --tool=callgrind --collect-atstart=no.
 *       fmi2GetDerivatives sets the recorded plant states (fmi2SetContinuousStates) and
 *       the recorded force under Model Exchange and asks for the derivatives.
 *
 *   host run [--steps N] [--split K] [--save FILE | --load FILE] DIR [ASSIGN...]
 *   host run3 [--steps N] DIR [ASSIGN...]
 *       The Gauss-Seidel closed loop through both FMUs of DIR, FMI 2.0 (run) or the FMI 3.0
 *       FMUs' own libraries (run3, binaries/<FMI 3.0 platform>): prints a digest of every
 *       exchanged value's bits and the last values, the same line for the same bits in
 *       either standard; run saves or loads both FMUs' serialized states at step K.
 *   host panic DIR
 *       The test-only panic FMU: fmi2Error, and the host lives on.
 *
 * ASSIGN is FMU.TYPE.VR=VALUE, FMU plant or controller, TYPE r (Real/Float64),
 * i (Integer/Int32) or b (Boolean), applied before initialisation. Any status other than
 * OK stops the host with the call's name (exit 1). */
#define _GNU_SOURCE
#ifdef _WIN32
/* Built by x86_64-w64-mingw32-gcc: the FMU's DLL from binaries/win64 (run under wine). */
#include <windows.h>
#define PLATFORM "win64"
#define PLATFORM3 "x86_64-windows"
#define SUFFIX ".dll"
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *library_symbol(void *h, const char *name) {
  return (void *)GetProcAddress((HMODULE)h, name);
}
static const char *library_error(void) { return "LoadLibraryA failed"; }
#elif defined(CRANE_STATIC_FMUS)
/* Built with the FMUs' sources compiled in, each under FMI2_FUNCTION_PREFIX=<id>_, the
 * way a PLC or HIL build links its models: master/c-host/static.c maps a library's path
 * to its FMU and a name to its prefixed function (scripts/check-sources.sh). */
#define PLATFORM "linux64"
#define PLATFORM3 "x86_64-linux"
#define SUFFIX ".so"
void *crane_static_open(const char *path);
void *crane_static_symbol(void *fmu, const char *name);
static void *open_library(const char *path) { return crane_static_open(path); }
static void *library_symbol(void *h, const char *name) { return crane_static_symbol(h, name); }
static const char *library_error(void) { return "not one of the FMUs linked in"; }
#else
#include <dlfcn.h>
#if defined(__aarch64__)
/* Built by zig cc for aarch64-linux-gnu (run under qemu-aarch64): FMI 2.0.5 §2.3 takes
 * FMI 3.0's platform tuple for platforms other than 32/64-bit x86. */
#define PLATFORM "aarch64-linux"
#define PLATFORM3 "aarch64-linux"
#elif defined(__arm__)
/* Built for armv7 hard-float (run under qemu-arm): the source-code FMU's library, in
 * FMI 3.0's aarch32-linux (docs/portability.md says why FMI 2.0 takes it too). */
#define PLATFORM "aarch32-linux"
#define PLATFORM3 "aarch32-linux"
#else
#define PLATFORM "linux64"
#define PLATFORM3 "x86_64-linux"
#endif
#define SUFFIX ".so"
/* RTLD_LOCAL: builds of the same FMU export the same names and must not meet. */
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *library_symbol(void *h, const char *name) { return dlsym(h, name); }
static const char *library_error(void) { return dlerror(); }
#endif
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"
#include "fmi3Functions.h"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define HAVE_CALLGRIND 1
#else
#define CALLGRIND_TOGGLE_COLLECT
#define HAVE_CALLGRIND 0
#endif

#include "crane_rk4.c"

#define H 1e-3
#define MAX_ASSIGN 64

static void usage(void);

static void die(const char *what) {
  fprintf(stderr, "host: %s\n", what);
  exit(1);
}

static void check2(fmi2Status s, const char *call) {
  if (s != fmi2OK) {
    fprintf(stderr, "host: %s returned status %d\n", call, (int)s);
    exit(1);
  }
}

static void check3(fmi3Status s, const char *call) {
  if (s != fmi3OK) {
    fprintf(stderr, "host: %s returned status %d\n", call, (int)s);
    exit(1);
  }
}

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                    fmi2String category, fmi2String message, ...) {
  (void)env;
  va_list args;
  va_start(args, message);
  fprintf(stderr, "[%s %s %d] ", name, category, (int)status);
  vfprintf(stderr, message, args);
  fputc('\n', stderr);
  va_end(args);
}

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                    fmi3String message) {
  (void)env;
  fprintf(stderr, "[%s %d] %s\n", category, (int)status, message);
}

/* One FMU library: the functions this host calls. */
typedef struct {
  char guid[128];
  int has_sensors; /* the plant has x_meas and theta_meas (builds since the rig) */
  fmi2InstantiateTYPE *instantiate;
  fmi2FreeInstanceTYPE *free_instance;
  fmi2SetupExperimentTYPE *setup;
  fmi2EnterInitializationModeTYPE *enter_init;
  fmi2ExitInitializationModeTYPE *exit_init;
  fmi2SetRealTYPE *set_real;
  fmi2GetRealTYPE *get_real;
  fmi2SetIntegerTYPE *set_integer;
  fmi2SetBooleanTYPE *set_boolean;
  fmi2DoStepTYPE *do_step;
  fmi2GetFMUstateTYPE *get_state;
  fmi2SetFMUstateTYPE *set_state;
  fmi2FreeFMUstateTYPE *free_state;
  fmi2SerializedFMUstateSizeTYPE *serialized_size;
  fmi2SerializeFMUstateTYPE *serialize;
  fmi2DeSerializeFMUstateTYPE *deserialize;
  fmi2NewDiscreteStatesTYPE *new_discrete_states;
  fmi2EnterContinuousTimeModeTYPE *enter_continuous;
  fmi2SetTimeTYPE *set_time;
  fmi2SetContinuousStatesTYPE *set_states;
  fmi2GetDerivativesTYPE *get_derivatives;
  fmi3InstantiateCoSimulationTYPE *instantiate3;
  fmi3FreeInstanceTYPE *free_instance3;
  fmi3EnterInitializationModeTYPE *enter_init3;
  fmi3ExitInitializationModeTYPE *exit_init3;
  fmi3SetFloat64TYPE *set_float64;
  fmi3GetFloat64TYPE *get_float64;
  fmi3SetInt32TYPE *set_int32;
  fmi3SetBooleanTYPE *set_boolean3;
  fmi3DoStepTYPE *do_step3;
} Lib;

typedef struct {
  int fmu; /* 0 plant, 1 controller */
  char type;
  unsigned vr;
  double value;
} Assign;

typedef struct {
  const char *label;
  Lib lib[2];
  Assign assign[MAX_ASSIGN];
  int n_assign;
} Config;

static const char *FMU_NAME[2] = {"fmu_plant", "fmu_controller"};  /* [0]: or fmu_panic */

static void parse_assign(Config *c, const char *s);

static void *sym(void *handle, const char *name) {
  void *p = library_symbol(handle, name);
  if (!p) {
    fprintf(stderr, "host: no symbol %s\n", name);
    exit(1);
  }
  return p;
}

/* The guid="..." of DIR/modelDescription.xml, and whether it declares x_meas. */
static void read_description(const char *dir, char *guid, int *has_sensors) {
  char path[8192];
  snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "host: cannot open %s\n", path);
    exit(1);
  }
  static char xml[1 << 20];
  size_t n = fread(xml, 1, sizeof xml - 1, f);
  fclose(f);
  xml[n] = 0;
  /* FMI 2.0's guid, or FMI 3.0's instantiationToken (the same hash of the table). */
  const char *g = strstr(xml, " guid=\"");
  if (g) g += 7;
  else if ((g = strstr(xml, " instantiationToken=\"")) != NULL) g += 21;
  else die("no guid or instantiationToken in modelDescription.xml");
  const char *end = strchr(g, '"');
  if (!end || end - g >= 127) die("bad guid");
  memcpy(guid, g, (size_t)(end - g));
  guid[end - g] = 0;
  *has_sensors = strstr(xml, "name=\"x_meas\"") != NULL;
}

/* BUILD/<id>: reads its description into LIB and opens binaries/PLATFORM_DIR/<id>. */
static void *open_fmu(Lib *lib, const char *build, int fmu, const char *platform_dir) {
  char dir[4096], so[8192];
  snprintf(dir, sizeof dir, "%s/%s", build, FMU_NAME[fmu]);
  snprintf(so, sizeof so, "%s/binaries/%s/%s" SUFFIX, dir, platform_dir, FMU_NAME[fmu]);
  read_description(dir, lib->guid, &lib->has_sensors);
  void *h = open_library(so);
  if (!h) {
    fprintf(stderr, "host: %s: %s\n", so, library_error());
    exit(1);
  }
  return h;
}

static void load(Lib *lib, const char *build, int fmu) {
  void *h = open_fmu(lib, build, fmu, PLATFORM);
  lib->instantiate = sym(h, "fmi2Instantiate");
  lib->free_instance = sym(h, "fmi2FreeInstance");
  lib->setup = sym(h, "fmi2SetupExperiment");
  lib->enter_init = sym(h, "fmi2EnterInitializationMode");
  lib->exit_init = sym(h, "fmi2ExitInitializationMode");
  lib->set_real = sym(h, "fmi2SetReal");
  lib->get_real = sym(h, "fmi2GetReal");
  lib->set_integer = sym(h, "fmi2SetInteger");
  lib->set_boolean = sym(h, "fmi2SetBoolean");
  lib->do_step = sym(h, "fmi2DoStep");
  lib->get_state = sym(h, "fmi2GetFMUstate");
  lib->set_state = sym(h, "fmi2SetFMUstate");
  lib->free_state = sym(h, "fmi2FreeFMUstate");
  lib->serialized_size = sym(h, "fmi2SerializedFMUstateSize");
  lib->serialize = sym(h, "fmi2SerializeFMUstate");
  lib->deserialize = sym(h, "fmi2DeSerializeFMUstate");
  /* Only the newer builds have these: looked up when used. */
  lib->new_discrete_states = library_symbol(h, "fmi2NewDiscreteStates");
  lib->enter_continuous = library_symbol(h, "fmi2EnterContinuousTimeMode");
  lib->set_time = library_symbol(h, "fmi2SetTime");
  lib->set_states = library_symbol(h, "fmi2SetContinuousStates");
  lib->get_derivatives = library_symbol(h, "fmi2GetDerivatives");
  lib->instantiate3 = library_symbol(h, "fmi3InstantiateCoSimulation");
  lib->free_instance3 = library_symbol(h, "fmi3FreeInstance");
  lib->enter_init3 = library_symbol(h, "fmi3EnterInitializationMode");
  lib->exit_init3 = library_symbol(h, "fmi3ExitInitializationMode");
  lib->set_float64 = library_symbol(h, "fmi3SetFloat64");
  lib->get_float64 = library_symbol(h, "fmi3GetFloat64");
  lib->set_int32 = library_symbol(h, "fmi3SetInt32");
  lib->set_boolean3 = library_symbol(h, "fmi3SetBoolean");
  lib->do_step3 = library_symbol(h, "fmi3DoStep");
}

/* An FMI 3.0 FMU's library, binaries/PLATFORM3/: its FMI 3.0 functions alone (a library
 * of one standard, as the source-code FMUs' armv7 ones are). */
static void load3(Lib *lib, const char *build, int fmu) {
  void *h = open_fmu(lib, build, fmu, PLATFORM3);
  lib->instantiate3 = sym(h, "fmi3InstantiateCoSimulation");
  lib->free_instance3 = sym(h, "fmi3FreeInstance");
  lib->enter_init3 = sym(h, "fmi3EnterInitializationMode");
  lib->exit_init3 = sym(h, "fmi3ExitInitializationMode");
  lib->set_float64 = sym(h, "fmi3SetFloat64");
  lib->get_float64 = sym(h, "fmi3GetFloat64");
  lib->set_int32 = sym(h, "fmi3SetInt32");
  lib->set_boolean3 = sym(h, "fmi3SetBoolean");
  lib->do_step3 = sym(h, "fmi3DoStep");
}

static void load_fmu_pair(Config *c, const char *build) {
  load(&c->lib[0], build, 0);
  load(&c->lib[1], build, 1);
}

static const fmi2CallbackFunctions CALLBACKS = {logger2, calloc, free, NULL, NULL};

static void apply2(const Config *c, int fmu, fmi2Component inst) {
  const Lib *l = &c->lib[fmu];
  for (int i = 0; i < c->n_assign; i++) {
    const Assign *a = &c->assign[i];
    if (a->fmu != fmu) continue;
    fmi2ValueReference vr = a->vr;
    if (a->type == 'r') {
      check2(l->set_real(inst, &vr, 1, &a->value), "fmi2SetReal (parameter)");
    } else if (a->type == 'i') {
      fmi2Integer v = (fmi2Integer)a->value;
      check2(l->set_integer(inst, &vr, 1, &v), "fmi2SetInteger (parameter)");
    } else {
      fmi2Boolean v = a->value != 0.0;
      check2(l->set_boolean(inst, &vr, 1, &v), "fmi2SetBoolean (parameter)");
    }
  }
}

/* An initialised FMI 2.0 instance of FMU (Co-Simulation or Model Exchange) at t = 0. */
static fmi2Component start2(const Config *c, int fmu, fmi2Type type) {
  const Lib *l = &c->lib[fmu];
  fmi2Component inst =
      l->instantiate(FMU_NAME[fmu], type, l->guid, "", &CALLBACKS, fmi2False, fmi2False);
  if (!inst) die("fmi2Instantiate returned NULL");
  apply2(c, fmu, inst);
  check2(l->setup(inst, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
  check2(l->enter_init(inst), "fmi2EnterInitializationMode");
  check2(l->exit_init(inst), "fmi2ExitInitializationMode");
  return inst;
}

static fmi3Instance start3(const Config *c, int fmu) {
  const Lib *l = &c->lib[fmu];
  if (!l->instantiate3) die("this build has no FMI 3.0");
  /* The instantiation token is the FMI 2.0 GUID (the table's hash). */
  fmi3Instance inst = l->instantiate3(FMU_NAME[fmu], l->guid, "", fmi3False, fmi3False,
                                      fmi3False, fmi3False, NULL, 0, NULL, logger3, NULL);
  if (!inst) die("fmi3InstantiateCoSimulation returned NULL");
  for (int i = 0; i < c->n_assign; i++) {
    const Assign *a = &c->assign[i];
    if (a->fmu != fmu) continue;
    fmi3ValueReference vr = a->vr;
    if (a->type == 'r') {
      check3(l->set_float64(inst, &vr, 1, &a->value, 1), "fmi3SetFloat64 (parameter)");
    } else if (a->type == 'i') {
      fmi3Int32 v = (fmi3Int32)a->value;
      check3(l->set_int32(inst, &vr, 1, &v, 1), "fmi3SetInt32 (parameter)");
    } else {
      fmi3Boolean v = a->value != 0.0;
      check3(l->set_boolean3(inst, &vr, 1, &v, 1), "fmi3SetBoolean (parameter)");
    }
  }
  check3(l->enter_init3(inst, fmi3False, 0.0, 0.0, fmi3False, 0.0),
         "fmi3EnterInitializationMode");
  check3(l->exit_init3(inst), "fmi3ExitInitializationMode");
  return inst;
}

/* The recorded closed loop: what each FMU receives at step k. */
static double *trace_force;     /* the plant's F */
static double *trace_measured;  /* the controller's x, v, theta, omega, F_applied */
static double *trace_state;     /* the plant's x, v, theta, omega after step k */

static const fmi2ValueReference PLANT_F = 10;
static const fmi2ValueReference PLANT_OUT[5] = {20, 21, 22, 23, 24};
static const fmi2ValueReference CONTROLLER_IN[5] = {30, 31, 32, 33, 34};
static const fmi2ValueReference CONTROLLER_F = 40;

static void record(const Config *c, int steps) {
  trace_force = malloc(sizeof(double) * (size_t)steps);
  trace_measured = malloc(sizeof(double) * 5 * (size_t)steps);
  trace_state = malloc(sizeof(double) * 4 * (size_t)steps);
  if (!trace_force || !trace_measured || !trace_state) die("out of memory");
  fmi2Component p = start2(c, 0, fmi2CoSimulation);
  fmi2Component k = start2(c, 1, fmi2CoSimulation);
  const Lib *pl = &c->lib[0], *kl = &c->lib[1];
  /* The controller reads the plant's sensors where it has them (x_meas, theta_meas). */
  const fmi2ValueReference sensed[5] = {27, 21, 28, 23, 24};
  const fmi2ValueReference *from = pl->has_sensors ? sensed : PLANT_OUT;
  for (int i = 0; i < steps; i++) {
    double t = i * H, *y = &trace_measured[5 * i];
    check2(pl->get_real(p, from, 5, y), "fmi2GetReal (plant)");
    check2(kl->set_real(k, CONTROLLER_IN, 5, y), "fmi2SetReal (controller)");
    check2(kl->do_step(k, t, H, fmi2True), "fmi2DoStep (controller)");
    check2(kl->get_real(k, &CONTROLLER_F, 1, &trace_force[i]), "fmi2GetReal (controller)");
    check2(pl->set_real(p, &PLANT_F, 1, &trace_force[i]), "fmi2SetReal (plant)");
    check2(pl->do_step(p, t, H, fmi2True), "fmi2DoStep (plant)");
    check2(pl->get_real(p, PLANT_OUT, 4, &trace_state[4 * i]), "fmi2GetReal (plant)");
  }
  pl->free_instance(p);
  kl->free_instance(k);
}

static double now(void) {
#ifdef _WIN32
  LARGE_INTEGER count, frequency;
  QueryPerformanceCounter(&count);
  QueryPerformanceFrequency(&frequency);
  return (double)count.QuadPart / (double)frequency.QuadPart;
#else
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
#endif
}

static volatile double sink;

/* Step i of the record replayed into FMU: set its inputs, fmi2DoStep, get its outputs;
 * the first status that is not OK. */
static fmi2Status replay_step(const Lib *l, fmi2Component inst, int fmu, int i, double *out) {
  fmi2Status s;
  if (fmu == 0) {
    if ((s = l->set_real(inst, &PLANT_F, 1, &trace_force[i])) != fmi2OK) return s;
    if ((s = l->do_step(inst, i * H, H, fmi2True)) != fmi2OK) return s;
    return l->get_real(inst, PLANT_OUT, 5, out);
  }
  if ((s = l->set_real(inst, CONTROLLER_IN, 5, &trace_measured[5 * i])) != fmi2OK) return s;
  if ((s = l->do_step(inst, i * H, H, fmi2True)) != fmi2OK) return s;
  return l->get_real(inst, &CONTROLLER_F, 1, out);
}

/* ns per replayed step of FMU in configuration c: set inputs, fmi2DoStep, get outputs. */
static double time_replay(const Config *c, int fmu, int steps) {
  const Lib *l = &c->lib[fmu];
  fmi2Component inst = start2(c, fmu, fmi2CoSimulation);
  double out[5], t0 = now();
  for (int i = 0; i < steps; i++) check2(replay_step(l, inst, fmu, i, out), "the replayed step");
  double elapsed = now() - t0;
  sink = out[0];
  l->free_instance(inst);
  return 1e9 * elapsed / steps;
}

/* The plain floor: the same crane in C, stepped with the same forces. */
static double time_floor(int steps) {
  const crane_params p = {24.0, 8.0, 1.2, 9.8};
  crane_state s = {0.0, 0.0, 0.0, 0.0};
  double t0 = now();
  for (int i = 0; i < steps; i++) crane_rk4_step(&p, &s, trace_force[i], 0.0, 0.0, H, 1e-4);
  double elapsed = now() - t0;
  sink = s.x;
  return 1e9 * elapsed / steps;
}

/* FNV-1a over the bits of each double: the same digest means the same bits. */
static uint64_t digest(uint64_t h, const double *v, int n) {
  for (int i = 0; i < n; i++) {
    uint64_t bits;
    memcpy(&bits, &v[i], sizeof bits);
    for (int b = 0; b < 8; b++) {
      h ^= (bits >> (8 * b)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  }
  return h;
}

/* Both FMUs' serialized states at one communication point, in one file: for each, its
 * length (8 bytes, little-endian) and its bytes. */
static void save_states(const Config *c, fmi2Component inst[2], const char *path) {
  FILE *f = fopen(path, "wb");
  if (!f) die("cannot write the state file");
  for (int fmu = 0; fmu < 2; fmu++) {
    const Lib *l = &c->lib[fmu];
    fmi2FMUstate state = NULL;
    size_t size = 0;
    check2(l->get_state(inst[fmu], &state), "fmi2GetFMUstate");
    check2(l->serialized_size(inst[fmu], state, &size), "fmi2SerializedFMUstateSize");
    fmi2Byte *bytes = malloc(size);
    if (!bytes) die("out of memory");
    check2(l->serialize(inst[fmu], state, bytes, size), "fmi2SerializeFMUstate");
    uint8_t length[8];
    for (int b = 0; b < 8; b++) length[b] = (uint8_t)((uint64_t)size >> (8 * b));
    if (fwrite(length, 1, 8, f) != 8 || fwrite(bytes, 1, size, f) != size) die("write failed");
    free(bytes);
    check2(l->free_state(inst[fmu], &state), "fmi2FreeFMUstate");
  }
  fclose(f);
}

static void load_states(const Config *c, fmi2Component inst[2], const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) die("cannot read the state file");
  for (int fmu = 0; fmu < 2; fmu++) {
    const Lib *l = &c->lib[fmu];
    uint8_t length[8];
    if (fread(length, 1, 8, f) != 8) die("the state file is short");
    uint64_t size = 0;
    for (int b = 0; b < 8; b++) size |= (uint64_t)length[b] << (8 * b);
    fmi2Byte *bytes = malloc(size ? size : 1);
    if (!bytes || fread(bytes, 1, size, f) != size) die("the state file is short");
    fmi2FMUstate state = NULL;
    check2(l->deserialize(inst[fmu], bytes, size, &state), "fmi2DeSerializeFMUstate");
    check2(l->set_state(inst[fmu], state), "fmi2SetFMUstate");
    check2(l->free_state(inst[fmu], &state), "fmi2FreeFMUstate");
    free(bytes);
  }
  fclose(f);
}

/* The Gauss-Seidel closed loop from step `from` (0, or a loaded state's) to `steps`:
 * prints the digest of every step's exchanged values (the plant's x_meas, v,
 * theta_meas, omega, F_applied, x, theta and the controller's F) from step `split` on,
 * and the last values in hexadecimal floating point. */
static int cmd_run(int argc, char **argv) {
  int steps = 20000, split = 0, i = 0;
  const char *save = NULL, *load = NULL;
  for (; i + 1 < argc && argv[i][0] == '-'; i += 2) {
    if (!strcmp(argv[i], "--steps")) steps = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--split")) split = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--save")) save = argv[i + 1];
    else if (!strcmp(argv[i], "--load")) load = argv[i + 1];
    else usage();
  }
  if (i >= argc || split < 0 || split > steps) usage();
  static Config c;
  c.label = argv[i];
  load_fmu_pair(&c, argv[i]);
  for (i++; i < argc; i++) parse_assign(&c, argv[i]);
  fmi2Component inst[2] = {start2(&c, 0, fmi2CoSimulation), start2(&c, 1, fmi2CoSimulation)};
  const Lib *pl = &c.lib[0], *kl = &c.lib[1];
  const fmi2ValueReference sensed[5] = {27, 21, 28, 23, 24}, truth[2] = {20, 22};
  int from = 0;
  if (load) {
    load_states(&c, inst, load);
    from = split;
  }
  uint64_t h = 0xcbf29ce484222325ULL;
  double y[5], x_theta[2], force = 0.0;
  for (int k = from; k < steps; k++) {
    if (save && k == split) save_states(&c, inst, save);
    double t = k * H;
    check2(pl->get_real(inst[0], sensed, 5, y), "fmi2GetReal (plant)");
    check2(kl->set_real(inst[1], CONTROLLER_IN, 5, y), "fmi2SetReal (controller)");
    check2(kl->do_step(inst[1], t, H, fmi2True), "fmi2DoStep (controller)");
    check2(kl->get_real(inst[1], &CONTROLLER_F, 1, &force), "fmi2GetReal (controller)");
    check2(pl->set_real(inst[0], &PLANT_F, 1, &force), "fmi2SetReal (plant)");
    check2(pl->do_step(inst[0], t, H, fmi2True), "fmi2DoStep (plant)");
    check2(pl->get_real(inst[0], truth, 2, x_theta), "fmi2GetReal (plant)");
    if (k >= split) {
      h = digest(h, y, 5);
      h = digest(h, x_theta, 2);
      h = digest(h, &force, 1);
    }
  }
  printf("steps %d..%d digest %016llx x %a theta %a F %a\n", split, steps,
         (unsigned long long)h, x_theta[0], x_theta[1], force);
  pl->free_instance(inst[0]);
  kl->free_instance(inst[1]);
  return 0;
}

/* The Gauss-Seidel closed loop of `run` through the FMI 3.0 libraries of DIR's FMI 3.0
 * FMUs (binaries/PLATFORM3), from step 0: the same digest as `run` prints for the same
 * bits, so that an FMI 3.0 build compares with an FMI 2.0 one. */
static int cmd_run3(int argc, char **argv) {
  int steps = 20000, i = 0;
  for (; i + 1 < argc && argv[i][0] == '-'; i += 2) {
    if (!strcmp(argv[i], "--steps")) steps = atoi(argv[i + 1]);
    else usage();
  }
  if (i >= argc || steps < 0) usage();
  static Config c;
  c.label = argv[i];
  load3(&c.lib[0], argv[i], 0);
  load3(&c.lib[1], argv[i], 1);
  for (i++; i < argc; i++) parse_assign(&c, argv[i]);
  fmi3Instance inst[2] = {start3(&c, 0), start3(&c, 1)};
  const Lib *pl = &c.lib[0], *kl = &c.lib[1];
  const fmi3ValueReference sensed[5] = {27, 21, 28, 23, 24}, truth[2] = {20, 22};
  uint64_t h = 0xcbf29ce484222325ULL;
  double y[5], x_theta[2], force = 0.0;
  fmi3Boolean event, terminate, early;
  fmi3Float64 last;
  for (int k = 0; k < steps; k++) {
    double t = k * H;
    check3(pl->get_float64(inst[0], sensed, 5, y, 5), "fmi3GetFloat64 (plant)");
    check3(kl->set_float64(inst[1], CONTROLLER_IN, 5, y, 5), "fmi3SetFloat64 (controller)");
    check3(kl->do_step3(inst[1], t, H, fmi3True, &event, &terminate, &early, &last),
           "fmi3DoStep (controller)");
    check3(kl->get_float64(inst[1], &CONTROLLER_F, 1, &force, 1), "fmi3GetFloat64 (controller)");
    check3(pl->set_float64(inst[0], &PLANT_F, 1, &force, 1), "fmi3SetFloat64 (plant)");
    check3(pl->do_step3(inst[0], t, H, fmi3True, &event, &terminate, &early, &last),
           "fmi3DoStep (plant)");
    check3(pl->get_float64(inst[0], truth, 2, x_theta, 2), "fmi3GetFloat64 (plant)");
    h = digest(h, y, 5);
    h = digest(h, x_theta, 2);
    h = digest(h, &force, 1);
  }
  printf("steps %d..%d digest %016llx x %a theta %a F %a\n", 0, steps, (unsigned long long)h,
         x_theta[0], x_theta[1], force);
  pl->free_instance3(inst[0]);
  kl->free_instance3(inst[1]);
  return 0;
}

/* The test-only panic FMU (tests/fmu-panic) of DIR/fmu_panic: its model panics in
 * fmi2DoStep (trigger = 1); the call must return fmi2Error, the instance must then be
 * freed without harm, and this host must go on (a second instance steps normally). */
static int cmd_panic(int argc, char **argv) {
  if (argc != 1) usage();
  static Lib l;
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", argv[0]);
  FMU_NAME[0] = "fmu_panic";
  load(&l, dir, 0);
  const fmi2ValueReference trigger = 0, y = 1;
  fmi2Status status[2];
  for (int attempt = 0; attempt < 2; attempt++) {
    fmi2Component inst =
        l.instantiate("fmu_panic", fmi2CoSimulation, l.guid, "", &CALLBACKS, fmi2False, fmi2False);
    if (!inst) die("fmi2Instantiate returned NULL");
    const double value = attempt == 0 ? 1.0 : 0.0;
    check2(l.setup(inst, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    check2(l.enter_init(inst), "fmi2EnterInitializationMode");
    check2(l.set_real(inst, &trigger, 1, &value), "fmi2SetReal (trigger)");
    check2(l.exit_init(inst), "fmi2ExitInitializationMode");
    status[attempt] = l.do_step(inst, 0.0, H, fmi2True);
    if (attempt == 1) {
      double steps = 0.0;
      check2(l.get_real(inst, &y, 1, &steps), "fmi2GetReal (y)");
      if (steps != 1.0) die("the second instance did not count its step");
    }
    l.free_instance(inst);
  }
  printf("panic in fmi2DoStep: status %d (fmi2Error = %d); a new instance then: status %d; "
         "the host lives on\n", (int)status[0], (int)fmi2Error, (int)status[1]);
  return status[0] == fmi2Error && status[1] == fmi2OK ? 0 : 1;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void parse_assign(Config *c, const char *s) {
  if (c->n_assign == MAX_ASSIGN) die("too many assignments");
  Assign *a = &c->assign[c->n_assign++];
  char fmu[16];
  if (sscanf(s, "%15[a-z].%c.%u=%lf", fmu, &a->type, &a->vr, &a->value) != 4 ||
      !strchr("rib", a->type))
    die("an assignment is FMU.TYPE.VR=VALUE, TYPE r, i or b");
  if (!strcmp(fmu, "plant")) a->fmu = 0;
  else if (!strcmp(fmu, "controller")) a->fmu = 1;
  else die("an assignment's FMU is plant or controller");
}

static void usage(void) {
  die("usage: host time [--rounds R] [--steps N] -- LABEL DIR [ASSIGN...] [-- ...]\n"
      "       host count CALL FMU [--steps N] DIR [ASSIGN...]\n"
      "       host run [--steps N] [--split K] [--save FILE | --load FILE] DIR [ASSIGN...]\n"
      "       host run3 [--steps N] DIR [ASSIGN...]\n"
      "       host panic DIR");
}

static int cmd_time(int argc, char **argv) {
  int rounds = 5, steps = 20000, n = 0, i = 0;
  static Config configs[16];
  for (; i < argc && strcmp(argv[i], "--"); i += 2) {
    if (i + 1 >= argc) usage();
    if (!strcmp(argv[i], "--rounds")) rounds = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--steps")) steps = atoi(argv[i + 1]);
    else usage();
  }
  while (i < argc && !strcmp(argv[i], "--")) {
    if (n == 16) die("at most 16 configurations");
    if (i + 2 >= argc) usage();
    Config *c = &configs[n++];
    c->label = argv[i + 1];
    load_fmu_pair(c, argv[i + 2]);
    for (i += 3; i < argc && strcmp(argv[i], "--"); i++) parse_assign(c, argv[i]);
  }
  if (n == 0 || rounds < 1 || steps < 1) usage();
  record(&configs[0], steps);
  double t[16][2][64], floor[64];
  if (rounds > 64) die("at most 64 rounds");
  for (int r = 0; r < rounds; r++) {
    floor[r] = time_floor(steps);
    for (int k = 0; k < n; k++)
      for (int fmu = 0; fmu < 2; fmu++) t[k][fmu][r] = time_replay(&configs[k], fmu, steps);
  }
  double m[16][2], mf = median(floor, rounds);
  for (int k = 0; k < n; k++)
    for (int fmu = 0; fmu < 2; fmu++) m[k][fmu] = median(t[k][fmu], rounds);
  printf("%d rounds of %d steps, medians in ns per step (set inputs, doStep, get outputs)\n",
         rounds, steps);
  printf("| configuration | plant | x first | x C floor | controller | x first |\n");
  printf("|---|---|---|---|---|---|\n");
  for (int k = 0; k < n; k++)
    printf("| %s | %.1f | %.3f | %.3f | %.1f | %.3f |\n", configs[k].label, m[k][0],
           m[k][0] / m[0][0], m[k][0] / mf, m[k][1], m[k][1] / m[0][1]);
  printf("| C RK4 floor (plant only) | %.1f | %.3f | 1 | | |\n", mf, mf / m[0][0]);
  return 0;
}

static int cmd_count(int argc, char **argv) {
  if (argc < 3) usage();
  const char *call = argv[0], *which = argv[1];
  int fmu = !strcmp(which, "plant") ? 0 : !strcmp(which, "controller") ? 1 : -1;
  if (fmu < 0) usage();
  int i = 2, steps = 2000;
  if (!strcmp(argv[i], "--steps")) {
    if (i + 2 >= argc) usage();
    steps = atoi(argv[i + 1]);
    i += 2;
  }
  static Config c;
  c.label = argv[i];
  load_fmu_pair(&c, argv[i]);
  for (i++; i < argc; i++) parse_assign(&c, argv[i]);
  if (!HAVE_CALLGRIND) die("built without valgrind/callgrind.h: nothing would be counted");
  record(&c, steps);
  const Lib *l = &c.lib[fmu];
  double out[5];
  if (!strcmp(call, "fmi2DoStep")) {
    fmi2Component inst = start2(&c, fmu, fmi2CoSimulation);
    for (int k = 0; k < steps; k++) {
      if (fmu == 0) check2(l->set_real(inst, &PLANT_F, 1, &trace_force[k]), "fmi2SetReal");
      else check2(l->set_real(inst, CONTROLLER_IN, 5, &trace_measured[5 * k]), "fmi2SetReal");
      CALLGRIND_TOGGLE_COLLECT;
      fmi2Status s = l->do_step(inst, k * H, H, fmi2True);
      CALLGRIND_TOGGLE_COLLECT;
      check2(s, "fmi2DoStep");
    }
    l->free_instance(inst);
  } else if (!strcmp(call, "cycle")) {
    /* What `host time` times: set the inputs, fmi2DoStep, get the outputs. */
    fmi2Component inst = start2(&c, fmu, fmi2CoSimulation);
    for (int k = 0; k < steps; k++) {
      CALLGRIND_TOGGLE_COLLECT;
      fmi2Status s = replay_step(l, inst, fmu, k, out);
      CALLGRIND_TOGGLE_COLLECT;
      check2(s, "the replayed step");
    }
    l->free_instance(inst);
  } else if (!strcmp(call, "fmi3DoStep")) {
    fmi3Instance inst = start3(&c, fmu);
    fmi3Boolean event, terminate, early;
    fmi3Float64 last;
    for (int k = 0; k < steps; k++) {
      if (fmu == 0) check3(l->set_float64(inst, &PLANT_F, 1, &trace_force[k], 1), "fmi3SetFloat64");
      else
        check3(l->set_float64(inst, CONTROLLER_IN, 5, &trace_measured[5 * k], 5),
               "fmi3SetFloat64");
      CALLGRIND_TOGGLE_COLLECT;
      fmi3Status s = l->do_step3(inst, k * H, H, fmi3True, &event, &terminate, &early, &last);
      CALLGRIND_TOGGLE_COLLECT;
      check3(s, "fmi3DoStep");
    }
    l->free_instance3(inst);
  } else if (!strcmp(call, "fmi2GetDerivatives")) {
    if (fmu != 0) die("only the plant has Model Exchange");
    if (!l->get_derivatives) die("this build has no Model Exchange");
    fmi2Component inst = start2(&c, 0, fmi2ModelExchange);
    fmi2EventInfo info = {fmi2True, 0, 0, 0, 0, 0.0};
    while (info.newDiscreteStatesNeeded)
      check2(l->new_discrete_states(inst, &info), "fmi2NewDiscreteStates");
    check2(l->enter_continuous(inst), "fmi2EnterContinuousTimeMode");
    double der[4];
    for (int k = 0; k < steps; k++) {
      check2(l->set_time(inst, (k + 1) * H), "fmi2SetTime");
      check2(l->set_real(inst, &PLANT_F, 1, &trace_force[k]), "fmi2SetReal");
      check2(l->set_states(inst, &trace_state[4 * k], 4), "fmi2SetContinuousStates");
      CALLGRIND_TOGGLE_COLLECT;
      fmi2Status s = l->get_derivatives(inst, der, 4);
      CALLGRIND_TOGGLE_COLLECT;
      check2(s, "fmi2GetDerivatives");
    }
    sink = der[0];
    l->free_instance(inst);
  } else {
    usage();
  }
  (void)out;
  printf("%s %s: %d calls counted\n", which, call, steps);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 2) usage();
  if (!strcmp(argv[1], "time")) return cmd_time(argc - 2, argv + 2);
  if (!strcmp(argv[1], "count")) return cmd_count(argc - 2, argv + 2);
  if (!strcmp(argv[1], "run")) return cmd_run(argc - 2, argv + 2);
  if (!strcmp(argv[1], "run3")) return cmd_run3(argc - 2, argv + 2);
  if (!strcmp(argv[1], "panic")) return cmd_panic(argc - 2, argv + 2);
  usage();
  return 2;
}
