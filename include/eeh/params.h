/* eeh/params.h: every model parameter, with its unit, and the registry.
 *
 * The struct below holds the values; the registry (eeh_param_table) is the
 * ONE table that names them: key, unit, default, allowed range and meaning.
 * Problem files, `--set key=value`, design variables of a study, range
 * checks and `eeh keys` all go through the registry, so a parameter added
 * there is available everywhere.
 *
 * Units are SI throughout. Sign convention: vertical displacements are
 * positive DOWNWARD (Zhai's convention), so static deflections and gravity
 * are positive. */
#ifndef EEH_PARAMS_H
#define EEH_PARAMS_H

#include <stddef.h>
#include "eeh/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { EEH_VEH_CAR = 0, EEH_VEH_LOADS = 1, EEH_VEH_WHEELSET = 2 } eeh_vehicle_kind;
typedef enum { EEH_CONTACT_LINEAR = 0, EEH_CONTACT_HERTZ = 1 } eeh_contact_law;
typedef enum {
    EEH_IRR_NONE = 0,
    EEH_IRR_HARMONIC,
    EEH_IRR_DIP,
    EEH_IRR_BUMP,
    EEH_IRR_GERMAN_LOW,
    EEH_IRR_GERMAN_HIGH,
    EEH_IRR_CHINESE,
    EEH_IRR_FRA6,
    EEH_IRR_CSV
} eeh_irr_kind;
typedef enum { EEH_INT_NEWMARK = 0, EEH_INT_CVODE = 1 } eeh_integrator;
typedef enum { EEH_MOUNT_NONE = 0, EEH_MOUNT_LEVER = 1, EEH_MOUNT_RAIL = 2 } eeh_mount;
typedef enum { EEH_COUPLING_TWO_WAY = 0, EEH_COUPLING_ONE_WAY = 1 } eeh_coupling;
/* how a one-way lever run is solved (eeh.oneway_method): the fast exact
 * path where it applies (auto), the fast path (refused where it does not
 * apply), Newmark time stepping (the reference) */
typedef enum { EEH_OW_AUTO = 0, EEH_OW_FAST = 1, EEH_OW_TIME = 2 } eeh_oneway_method;
typedef enum { EEH_RUN_TRACK = 0, EEH_RUN_SHAKER = 1, EEH_RUN_ANALYTIC = 2 } eeh_run_kind;
typedef enum { EEH_RAIL_SLIDING = 0, EEH_RAIL_FULL = 1, EEH_RAIL_AUTO = 2 } eeh_rail;
/* S-N curve of the lever's material (lever.material; docs/model.md, "Fatigue") */
/* the harvester's circuit (harvester.circuit) and storage (harvester.storage) */
typedef enum { EEH_CIRCUIT_RESISTIVE = 0, EEH_CIRCUIT_BRIDGE = 1 } eeh_circuit;
typedef enum { EEH_STORE_CAPACITOR = 0, EEH_STORE_BATTERY = 1 } eeh_storage;
typedef enum { EEH_MAT_NONE = 0, EEH_MAT_STEEL = 1, EEH_MAT_ALUMINIUM = 2, EEH_MAT_CUSTOM = 3 } eeh_material;

#define EEH_PATH_LEN 256
/* Most harvesters of one array (eeh.count, or the entries of eeh.positions). */
#define EEH_MAX_EEH 32
/* Most cars of a train (the vehicle.cars maximum, a CRH380AL set). */
#define EEH_MAX_CARS 16

typedef struct eeh_params {
    int run_kind;               /* eeh_run_kind: coupled track run, shaker test, analytic test objective */
    double analytic_x;          /* 1, variables of the analytic test objective */
    double analytic_y;          /* 1 */
    double analytic_s;          /* 1, scenario parameter s of the robust test objective analytic_q = (x - s)^2 */

    /* --- vehicle: paper Table 2, FULL-CAR values; the model runs the half
     *     car on one rail (all masses, inertias, suspension values x 0.5) --- */
    int vehicle_kind;           /* eeh_vehicle_kind */
    double speed;               /* m/s, train speed */
    double car_mass;            /* kg, car body M_c (full car) */
    double car_inertia;         /* kg m^2, car body pitch J_c (full car) */
    double bogie_mass;          /* kg, M_t per bogie (full car) */
    double bogie_inertia;       /* kg m^2, J_t per bogie (full car) */
    double wheelset_mass;       /* kg, M_w per wheelset (full car) */
    double k_primary;           /* N/m, K_z1 per wheelset (both axle boxes) */
    double c_primary;           /* N s/m, C_z1 per wheelset */
    double k_secondary;         /* N/m, K_z2 per bogie (both air springs) */
    double c_secondary;         /* N s/m, C_z2 per bogie */
    double half_bogie_spacing;  /* m, l_c (half distance between bogie centres) */
    double half_axle_spacing;   /* m, l_t (half distance between axles of a bogie) */
    double wheel_radius;        /* m, for the Hertz constant */
    double gravity;             /* m/s^2 */
    double wheel_load;          /* N per wheel for kinds loads/wheelset; 0 = car's static share */
    int n_loads;                /* count of constant loads (kind loads), laid out like the car's wheels */
    int cars;                   /* identical cars of the train (kinds car and loads), one behind the other */
    double car_length;          /* m, distance between the same axle of consecutive cars (length over couplers) */

    /* --- rail: CHN60, one rail, Euler-Bernoulli beam --- */
    double rail_EI;             /* N m^2 */
    double rail_mass;           /* kg/m */

    /* --- discrete supports: chain pad -> mass1 -> layer2 -> mass2 -> layer3 -> ground --- */
    double spacing;             /* m, rail seat spacing */
    int layers;                 /* 1 = rail on pads over rigid ground; 2 = + slab share; 3 = + further mass */
    double pad_k;               /* N/m per rail seat */
    double pad_c;               /* N s/m per rail seat */
    double mass1;               /* kg per rail seat (slab share, or sleeper) */
    double k2;                  /* N/m per rail seat, layer under mass1 */
    double c2;                  /* N s/m per rail seat */
    double mass2;               /* kg per rail seat (e.g. ballast), layers = 3 */
    double k3;                  /* N/m per rail seat, layer under mass2 */
    double c3;                  /* N s/m per rail seat */
    int elements_per_bay;       /* rail finite elements per support bay */
    double end_margin;          /* m, rail beyond the extreme wheel positions at each end */
    int rail;                   /* eeh_rail: what a Newmark step carries (sliding window, the full rail, or auto: the shorter) */

    /* --- wheel-rail contact --- */
    int contact_law;            /* eeh_contact_law */
    double hertz_G;             /* m/N^(2/3), Hertz constant; 0 = Zhai's cone tread 4.57e-8 R^-0.149 */
    double contact_k;           /* N/m, linear contact stiffness; 0 = linearise the Hertz law at the static load */

    /* --- track irregularity (r positive = rail surface lower, a dip) --- */
    int irr_kind;               /* eeh_irr_kind */
    double irr_amplitude;       /* m, harmonic amplitude, or depth/height of a dip/bump */
    double irr_wavelength;      /* m, harmonic wavelength, or length of a dip/bump */
    double irr_position;        /* m, dip/bump centre relative to the observation point */
    double irr_lambda_min;      /* m, shortest wavelength of a random sample */
    double irr_lambda_max;      /* m, longest wavelength of a random sample */
    double irr_scale;           /* 1, multiplies the irregularity (random and csv) */
    int irr_seed;               /* seed of the random sample */
    int irr_components;         /* cosine components of a random sample; 0 = auto (eeh_irreg_components) */
    char irr_file[EEH_PATH_LEN];/* CSV (x m, r m) for kind csv */

    /* --- time integration --- */
    int integrator;             /* eeh_integrator */
    double dt;                  /* s, Newmark step; CVODE output interval */
    double newmark_beta;        /* 1 */
    double newmark_gamma;       /* 1 */
    double rtol;                /* 1, CVODE relative tolerance */
    double atol;                /* m, CVODE absolute tolerance on displacements (velocities: x 1000 1/s) */
    double duration;            /* s, simulated time; 0 = derived from the travel */
    double max_memory;          /* B, largest recorded trace a run may need (eeh_run_plan.trace_bytes) */

    /* --- observation and evaluation window --- */
    double obs_offset;          /* m, observation point (= harvester position) past a support */
    double window_margin;       /* m, window starts with the first wheel this far before the point */
    double run_in;              /* m, travel before the window (start-up transient) */

    /* --- the EEH: lever --- */
    int mount;                  /* eeh_mount: none, lever, or harvester directly on the rail */
    int coupling;               /* eeh_coupling */
    int oneway_method;          /* eeh_oneway_method (-): how a one-way lever run is solved */
    double lever_ratio;         /* 1, r_l = l_a / l_b */
    double lever_EI;            /* N m^2, E_l I_l (ignored when lever_E > 0) */
    double lever_mass;          /* kg/m, m_l (ignored when lever_E > 0) */
    double lever_lb;            /* m, near arm l_b (rail to hinge) */
    double lever_loss;          /* 1, structural loss factor (viscous equivalent at the first mode) */
    double lever_tip_mass;      /* kg, harvester moving part at the far end */
    int lever_elements;         /* finite elements along the lever */
    double lever_k_conn;        /* N/m, rail-lever connection stiffness; 0 = rigid */
    double lever_E;             /* Pa, material modulus; > 0 = lever given by section */
    double lever_density;       /* kg/m^3 */
    double lever_width;         /* m, rectangular section width */
    double lever_height;        /* m, rectangular section height (bending direction) */
    double lever_section_modulus; /* m^3, W = I / c of a lever given by EI and m_l (0 = not given; the
                                 * section form has W = b h^2 / 6) */
    int lever_material;         /* eeh_material: the S-N curve of the fatigue figures (none = no fatigue) */
    double sn_m;                /* 1, Basquin exponent m of N = (C / ds)^m (lever.material = custom) */
    double sn_dsigma_c;         /* Pa, reference stress range at 2e6 cycles (custom): C = ds_c (2e6)^(1/m) */
    double sn_limit;            /* Pa, endurance limit: stress ranges below it do no damage (custom) */

    /* --- the EEH: electromagnetic harvester --- */
    double Cl;                  /* N s/m, equivalent damping C_l (ignored when Bl > 0) */
    double Bl;                  /* V s/m = N/A, flux-linkage coefficient; > 0 = physical harvester */
    double R_internal;          /* ohm, coil resistance R_i */
    double R_load;              /* ohm, load resistance R_l */
    double inductance;          /* H, coil inductance L */
    double harvester_k;         /* N/m, suspension spring between far end (magnet) and coil: the
                                 * magnetic spring of the paper's Sec. 3 device; 0 = none */
    int circuit;                /* eeh_circuit: resistive load R_load, or a full-wave diode bridge into storage */
    double diode_vf;            /* V, forward drop of each bridge diode (diode_is = 0) */
    double diode_is;            /* A, Shockley saturation current (> 0: V_d = n V_T ln(1 + i / I_s)) */
    double diode_n;             /* 1, Shockley ideality factor */
    int storage;                /* eeh_storage: capacitor or battery behind the bridge */
    double store_C;             /* F, storage capacitance */
    double store_V0;            /* V, capacitor voltage at t = 0 */
    double store_R_leak;        /* ohm, capacitor leakage (self-discharge) resistance */
    double store_V;             /* V, battery voltage (constant) */
    double store_R;             /* ohm, battery internal resistance */
    double stroke_limit;        /* m, end stops at +-stroke_limit of the far end relative to the coil (0 = none) */
    double stop_k;              /* N/m, stop contact stiffness (penalty) */
    double stop_c;              /* N s/m, stop contact damping (only while in contact, force never pulls) */

    /* --- the sensor node the harvester feeds (figure measurements_per_day) --- */
    double node_measurement_energy; /* J per measurement (sense, process, transmit); 0 = no node figure */
    double node_standby_power;  /* W, drawn all day between measurements */

    /* --- arrays of harvesters: each one a full lever + harvester --- */
    int eeh_count;              /* 1, harvesters at eeh_pitch from the observation point */
    double eeh_pitch;           /* m, distance between neighbours; 0 = track.spacing */
    char eeh_positions[EEH_PATH_LEN]; /* list of m, offsets from the observation point (ascending);
                                 * "" = eeh_count harvesters at eeh_pitch */

    /* --- shaker test (run kind shaker): magnet on a magnetic spring --- */
    double shaker_mass;         /* kg, floating magnet */
    double shaker_k;            /* N/m, linearised magnetic spring */
    double shaker_k3;           /* N/m^3, cubic term of the magnetic spring (0 = linear) */
    double shaker_c;            /* N s/m, mechanical damping */
    double shaker_frequency;    /* Hz, base excitation */
    double shaker_amplitude;    /* m, base displacement amplitude */
    double shaker_cycles;       /* 1, excitation cycles simulated */
} eeh_params;

/* EEH_PT_LIST: a list of reals in the key's unit, each in [lo, hi],
 * strictly ascending, at most EEH_MAX_EEH of them, given separated by
 * commas or blanks and stored as text (canonical: ", "-separated,
 * shortest round-trip form); "" = empty. */
typedef enum { EEH_PT_REAL = 0, EEH_PT_INT = 1, EEH_PT_ENUM = 2, EEH_PT_PATH = 3, EEH_PT_LIST = 4 } eeh_param_type;

typedef struct eeh_param_info {
    const char *key;          /* "section.name" as in problem files */
    eeh_param_type type;
    size_t offset;            /* offsetof(eeh_params, field) */
    const char *unit;         /* SI unit, "1" for dimensionless, "-" for enums/paths */
    double def;               /* default (enum: index; path: unused) */
    double lo, hi;            /* allowed closed range (enum: 0..n-1) */
    int lo_open;              /* 1: the lower bound itself is not allowed */
    const char *const *names; /* enum value names, NULL-terminated; an INT key's word for its value 0
                               * outside [lo, hi] (names[0], e.g. "auto"); NULL otherwise */
    const char *doc;          /* meaning and source */
} eeh_param_info;

/* The registry. eeh_param_find also takes an alias key and then gives the
 * entry of the parameter the alias sets (one concept, one place). */
const eeh_param_info *eeh_param_table(size_t *count);
const eeh_param_info *eeh_param_find(const char *key);
/* 1 if a and b name the same registry parameter (a key and its alias, or
 * the same key twice), 0 otherwise (also when either is unknown). Every
 * check "is this key already a design variable / already listed" compares
 * with this, so that an alias never gets past it. */
int eeh_param_same(const char *a, const char *b);

/* An alias: another name and unit for one registry parameter, e.g.
 * vehicle.speed_kmh for vehicle.speed in km/h. It is accepted wherever a
 * key is (problem files, --set, design variables, eeh_params_set/get);
 * it has no storage of its own: the value is converted and stored in the
 * parameter, value_si = value / per_si. */
typedef struct eeh_param_alias {
    const char *key;     /* "vehicle.speed_kmh" */
    const char *target;  /* "vehicle.speed" */
    const char *unit;    /* "km/h" */
    double per_si;       /* alias units per SI unit of the target: 3.6 (km/h per m/s) */
    const char *doc;
} eeh_param_alias;
const eeh_param_alias *eeh_param_aliases(size_t *count);
const eeh_param_alias *eeh_param_alias_find(const char *key);
/* Unit of a key as the user gives it: the alias's own unit, else the
 * registry's; "" for an unknown key. */
const char *eeh_param_unit(const char *key);

/* The abbreviations the registry's docs use for their sources ("TP", "MN",
 * "Table 2", ...), each with what it stands for. */
typedef struct eeh_param_source {
    const char *abbrev;
    const char *meaning;
} eeh_param_source;
const eeh_param_source *eeh_param_sources(size_t *count);

/* Defaults from the registry. */
void eeh_params_default(eeh_params *p);

/* Parse a textual value through the registry and store it (range checked).
 * The error names the key and what is allowed; callers prefix the source. */
eeh_status eeh_params_set(eeh_params *p, const char *key, const char *value, eeh_error *err);
/* Numeric set/get by key (REAL and INT keys; enums by index). */
eeh_status eeh_params_set_number(eeh_params *p, const char *key, double v, eeh_error *err);
eeh_status eeh_params_get_number(const eeh_params *p, const char *key, double *v, eeh_error *err);
/* Value as text (for reports and `eeh keys`). */
void eeh_params_format(const eeh_params *p, const eeh_param_info *info, char *buf, size_t n);
/* Range text such as "(0, 150]" or "one of: newmark, cvode". */
void eeh_param_range_text(const eeh_param_info *info, char *buf, size_t n);

/* Named parameter sets (`[problem] parameter_set = NAME` in a problem file,
 * docs/problem-format.md): the set's text (INI, model sections only) and its
 * length, or NULL for an unknown name; the names, comma-separated. */
const char *eeh_parameter_set_text(const char *name, size_t *len);
void eeh_parameter_set_names(char *buf, size_t n);
/* The values of a list key's text (EEH_PT_LIST storage): their count
 * (at most max stored in x), or -1 if the text is not a valid list. */
int eeh_params_list_parse(const char *text, double *x, int max);
/* The harvesters of the array: their count n (1..EEH_MAX_EEH) and offsets
 * x[0..n-1] (m, from the observation point, ascending): eeh.positions if
 * given, else eeh.count at eeh.pitch (0 = track.spacing) from 0. Also
 * for eeh.mount = none (the companion run without the EEH uses the same
 * mesh and window). */
int eeh_params_eeh_offsets(const eeh_params *p, double x[EEH_MAX_EEH]);
/* Checks that involve several keys; run after all sets. */
eeh_status eeh_params_check(const eeh_params *p, eeh_error *err);
/* The one number parser of every value eeh reads (keys, study settings,
 * lists, weights, targets): optional blanks, a decimal real
 * [+-]DIGITS[.DIGITS][(e|E)[+-]DIGITS] (also .5 and 5.), optional blanks.
 * Returns 1 with *v, or 0 for anything else: hexadecimal (0x10, which
 * strtod reads as 16), inf, nan, a value beyond the doubles (1e999) or
 * below the normal ones (1e-400, which strtod reads as 0). *end_out, if
 * not NULL, receives the end of the number (then text may follow it:
 * lists); with end_out NULL the whole text must be the number. */
int eeh_parse_number(const char *text, double *v, const char **end_out);
/* The harvester places (eeh.positions, or eeh.count at eeh.pitch, from the
 * observation point): consecutive harvesters at least eeh_params_min_gap
 * apart, and each harvester's place in its support bay (the rail mesh
 * repeats every track.spacing) on a rail seat or at least the gap from it,
 * and on another harvester's place or at least the gap from it. Part of
 * eeh_params_check; the message names the key, the harvesters and the gap. */
eeh_status eeh_params_check_places(const eeh_params *p, eeh_error *err);
/* The minimum gap, m: 1 % of a rail element, track.spacing /
 * track.elements_per_bay / 100 (1.5 mm at the defaults). */
double eeh_params_min_gap(const eeh_params *p);

#ifdef __cplusplus
}
#endif
#endif
