/* The FMI 3.0 editions behind the harnesses' fmu_lib (fmu_loader.h): fmu_load calls
 * fmu3_load for a modelDescription.xml of fmiVersion 3.0. Every array variable is
 * listed as its scalar elements ("J[1,2]", row-major, as the 2.0 editions name them),
 * and fmu_lib's functions are FMI 2.0-shaped adapters of the fmi3 ones, so that one
 * driver runs both editions:
 *   fmi2SetupExperiment + fmi2EnterInitializationMode  -> fmi3EnterInitializationMode
 *   fmi2Get/SetReal, Integer, Boolean -> fmi3Get/SetFloat64, Int32, Int64 (Enumerations),
 *       Boolean on whole arrays: one call per type for every array the elements belong
 *       to; a set fills the elements not given with the last values set (or the start
 *       values), since an FMI 3.0 array is set whole
 *   fmi2DoStep -> fmi3DoStep, the FMU-state functions -> their fmi3 namesakes.
 * A value reference the description does not name is passed on as it is (one value),
 * so that the FMU's own refusal is what the caller sees. */
#ifndef FMU3_LOADER_H
#define FMU3_LOADER_H

#include "fmu_loader.h"

/* Loads the unpacked FMI 3.0 FMU in `folder`, whose description is `xml`. */
bool fmu3_load(fmu_lib *lib, const char *folder, const char *xml);
void fmu3_unload(fmu_lib *lib);

/* fmi3InstantiateCoSimulation; the logger of `callbacks` gets the messages. */
fmi2Component fmu3_instantiate(const fmu_lib *lib, const char *name, const char *token, const char *resource_path,
                               const fmi2CallbackFunctions *callbacks, bool logging_on);

#endif
