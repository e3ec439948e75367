/* eeh/eeh.h: the whole public API of libeeh in one include.
 *
 *   #include <eeh/eeh.h>      cc prog.c $(pkg-config --cflags --libs eeh)
 *                             or find_package(eeh) + target_link_libraries(prog eeh::eeh)
 *
 * eeh/api.h is the stable part (opaque eeh_case, parameters by registry key,
 * results as JSON text): a program using only it keeps working with a newer
 * libeeh.so. The other headers expose the library's structs (eeh_params,
 * eeh_summary, eeh_study, ...) for programs that build against one version;
 * their layout changes when parameters or figures are added. Units are SI
 * throughout. See the README, "Linking the library", and docs/library.md. */
#ifndef EEH_EEH_H
#define EEH_EEH_H

#include "eeh/version.h"
#include "eeh/status.h"
#include "eeh/api.h"
#include "eeh/params.h"
#include "eeh/problem.h"
#include "eeh/sim.h"
#include "eeh/evaluate.h"
#include "eeh/irregularity.h"
#include "eeh/modes.h"
#include "eeh/io.h"
#include "eeh/report.h"
#include "eeh/study.h"

#endif
