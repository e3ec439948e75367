/* eeh_version (eeh/api.h): the library's version, a leaf that every floor
 * (report/, study/, api/) may call without depending on the API layer.
 * EEH_VERSION is the project version CMake passes to every library source. */
#include "eeh/api.h"

#ifndef EEH_VERSION
#define EEH_VERSION "unknown"
#endif

const char *eeh_version(void) { return EEH_VERSION; }
