/* vehicle.h: the vehicle block of the assembled system (internal): the
 * train of vehicle.cars identical cars, their wheels and DOFs.
 *
 * vehicle.kind = car: vehicle.cars half cars on one rail (docs/model.md,
 * "Vehicle" and "Trains"; paper Eq. 1, Table 2 full-car values x 0.5),
 * identical and uncoupled (a coupler's forces act along the track, not
 * vertically), one every vehicle.car_length: car c's wheels sit
 * c x car_length behind the lead car's. Wheels are ordered front first.
 * The DOFs are numbered last in the model, from v0:
 *     v0 + i, i < 4 cars          every wheel, front first (the contact
 *                                 module's wheel i is DOF v0 + i)
 *     v0 + 4 cars + 6 c + {0..5}  car c: front bogie (z, pitch), rear bogie
 *                                 (z, pitch), body (z, pitch)
 * so one car is numbered as it always was: wheels 1-4, front bogie, rear
 * bogie, body (10 DOFs). wheelset: one wheel DOF; loads: no DOF (constant
 * moving loads, n_loads per car laid out like a car's wheels). The vehicle
 * touches the track only through the contacts (model/contact.h). */
#ifndef EEH_MODEL_VEHICLE_H
#define EEH_MODEL_VEHICLE_H

#include <stddef.h>

#include "eeh/params.h"
#include "model/assembler.h"

#define EEH_VEHICLE_CAR_DOFS 10 /* per car */
#define EEH_MAX_WHEELS (4 * EEH_MAX_CARS)

/* Wheels (or constant loads) of the vehicle: of every car of the train. */
int eeh_vehicle_wheels(const eeh_params *p);
/* Their offsets (m) behind the front wheel, increasing, eeh_vehicle_wheels(p)
 * values. */
void eeh_vehicle_offsets(const eeh_params *p, double *off);
/* Offset of the last wheel behind the front wheel (m): the train's first to
 * last axle, (cars - 1) car_length + 2 l_c + 2 l_t for cars. */
double eeh_vehicle_span(const eeh_params *p);
/* DOFs of the vehicle block (the wheel DOFs first): 10 per car. */
size_t eeh_vehicle_ndof(const eeh_params *p);
/* Body bounce DOF of the lead car of the block starting at v0, EEH_NONE
 * without a car. */
size_t eeh_vehicle_body_dof(const eeh_params *p, size_t v0);
/* Static wheel-rail force per wheel (N): the half car's weight shared
 * equally, (M_c / 2 + M_t + 2 M_w) g / 4, the same for every car; or
 * vehicle.wheel_load for loads and a wheelset. */
double eeh_vehicle_wheel_load(const eeh_params *p);
/* Stamp masses, suspensions and weights of the block starting at v0 (P0:
 * the static wheel load a wheelset carries). */
void eeh_vehicle_stamp(const eeh_params *p, size_t v0, double P0, eeh_asm *a);

#endif
