/* The FMUs linked into the C host (host.c built with -DCRANE_STATIC_FMUS): the plant, the
 * controller and the test-only panic FMU, each compiled from its source-code FMU's
 * sources with FMI2_FUNCTION_PREFIX=<id>_, all in one executable. A "library" is an FMU's
 * table of the functions host.c looks up, by the FMU's name in the path it opens. */
#include <stddef.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#define FUNCTIONS(X, id)                                                             \
  X(id, fmi2Instantiate) X(id, fmi2FreeInstance) X(id, fmi2SetupExperiment)          \
  X(id, fmi2EnterInitializationMode) X(id, fmi2ExitInitializationMode)               \
  X(id, fmi2SetReal) X(id, fmi2GetReal) X(id, fmi2SetInteger) X(id, fmi2SetBoolean)  \
  X(id, fmi2DoStep) X(id, fmi2GetFMUstate) X(id, fmi2SetFMUstate)                   \
  X(id, fmi2FreeFMUstate) X(id, fmi2SerializedFMUstateSize)                          \
  X(id, fmi2SerializeFMUstate) X(id, fmi2DeSerializeFMUstate)                        \
  X(id, fmi2NewDiscreteStates) X(id, fmi2EnterContinuousTimeMode) X(id, fmi2SetTime) \
  X(id, fmi2SetContinuousStates) X(id, fmi2GetDerivatives)

#define DECLARE(id, f) extern f##TYPE id##_##f;
#define ENTRY(id, f) {#f, (void *)id##_##f},

FUNCTIONS(DECLARE, fmu_plant)
FUNCTIONS(DECLARE, fmu_controller)
FUNCTIONS(DECLARE, fmu_panic)

typedef struct {
  const char *name;
  void *function;
} Entry;

static const Entry PLANT[] = {FUNCTIONS(ENTRY, fmu_plant){NULL, NULL}};
static const Entry CONTROLLER[] = {FUNCTIONS(ENTRY, fmu_controller){NULL, NULL}};
static const Entry PANIC[] = {FUNCTIONS(ENTRY, fmu_panic){NULL, NULL}};

void *crane_static_open(const char *path) {
  const char *file = strrchr(path, '/');
  file = file ? file + 1 : path;
  if (!strncmp(file, "fmu_plant.", 10)) return (void *)PLANT;
  if (!strncmp(file, "fmu_controller.", 15)) return (void *)CONTROLLER;
  if (!strncmp(file, "fmu_panic.", 10)) return (void *)PANIC;
  return NULL;
}

void *crane_static_symbol(void *fmu, const char *name) {
  const Entry *e;
  for (e = (const Entry *)fmu; e->name != NULL; e++) {
    if (!strcmp(e->name, name)) return e->function;
  }
  return NULL;
}
