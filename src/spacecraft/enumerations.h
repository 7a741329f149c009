/* The FMI enumeration types of the models. Their values are those of
 * attitude_set (attitude.h), reference_frame (dynamics.h) and loop_coupling (loop.h). */
#ifndef ENUMERATIONS_H
#define ENUMERATIONS_H

#include "fmu_model.h"

extern const fmu_enum_type PARAMETERIZATION_TYPE;
extern const fmu_enum_type REFERENCE_FRAME_TYPE;

/* The values of loop_coupling (loop.h): AttitudeLoop's coupling parameter. */
extern const fmu_enum_type COUPLING_TYPE;

/* The first two, in the order every FMU declares them. */
extern const fmu_enum_type *const ENUMERATION_TYPES[2];

#endif
