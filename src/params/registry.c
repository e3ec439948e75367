/* registry.c: the ONE table of parameters (key, unit, default, range, doc),
 * its aliases (other names and units of a parameter) and the sources its
 * docs cite (sources[] below: "Table 2", "TP", "MN", ...). */
#include <float.h>
#include <stddef.h>
#include <string.h>

#include "eeh/params.h"

static const char *const run_names[] = {"track", "shaker", "analytic", NULL};
static const char *const vehicle_names[] = {"car", "loads", "wheelset", NULL};
static const char *const contact_names[] = {"linear", "hertz", NULL};
static const char *const irr_names[] = {"none",       "harmonic",    "dip",     "bump", "german_low",
                                        "german_high", "chinese",    "fra6",    "csv",  NULL};
static const char *const int_names[] = {"newmark", "cvode", NULL};
static const char *const mount_names[] = {"none", "lever", "rail", NULL};
static const char *const coupling_names[] = {"two_way", "one_way", NULL};
static const char *const ow_method_names[] = {"auto", "fast", "time", NULL};
static const char *const rail_names[] = {"sliding", "full", "auto", NULL};
/* an integer key whose value 0 is written as a word (EEH_PT_INT with names) */
static const char *const auto_names[] = {"auto", NULL};
static const char *const circuit_names[] = {"resistive", "bridge", NULL};
static const char *const storage_names[] = {"capacitor", "battery", NULL};
static const char *const material_names[] = {"none", "steel", "aluminium", "custom", NULL};

#define OFF(f) offsetof(eeh_params, f)
#define R(key, f, unit, def, lo, hi, doc) {key, EEH_PT_REAL, OFF(f), unit, def, lo, hi, 0, NULL, doc}
#define RP(key, f, unit, def, hi, doc) {key, EEH_PT_REAL, OFF(f), unit, def, 0.0, hi, 1, NULL, doc}
#define I(key, f, def, lo, hi, doc) {key, EEH_PT_INT, OFF(f), "1", def, lo, hi, 0, NULL, doc}
#define IA(key, f, lo, hi, doc) {key, EEH_PT_INT, OFF(f), "1", 0, lo, hi, 0, auto_names, doc}
#define E(key, f, names, n, def, doc) {key, EEH_PT_ENUM, OFF(f), "-", def, 0, (n) - 1, 0, names, doc}

static const eeh_param_info table[] = {
    E("run.kind", run_kind, run_names, 3, 0,
      "track: the coupled vehicle-track system; shaker: the harvester alone on a shaker (paper Sec. 3); "
      "analytic: a closed-form test objective (summary figure analytic_f) for verifying the optimiser"),
    R("analytic.x", analytic_x, "1", 2.0, -100.0, 100.0, "first variable of the analytic test objective"),
    R("analytic.y", analytic_y, "1", 2.0, -100.0, 100.0, "second variable of the analytic test objective"),
    R("analytic.s", analytic_s, "1", 0.0, -100.0, 100.0,
      "scenario parameter of the robust test objective analytic_q = (analytic.x - analytic.s)^2 (set per [scenario])"),

    /* vehicle */
    E("vehicle.kind", vehicle_kind, vehicle_names, 3, 0,
      "car: 10-DOF half car on one rail (paper Eq. 1); loads: constant moving loads; wheelset: one wheelset under a static load"),
    R("vehicle.speed", speed, "m/s", 300.0 / 3.6, 0.0, 150.0, "train speed (default 300 km/h; TP: the car runs 250-350 km/h); with solver.duration = 0 the run "
      "lasts travel / speed, limited like solver.duration (1000 s) and to 1e7 steps of solver.dt"),
    RP("vehicle.car_mass", car_mass, "kg", 34000.0, 1e6, "car body mass M_c, full car (Table 2)"),
    RP("vehicle.car_inertia", car_inertia, "kg m^2", 2.278e6, 1e9, "car body pitch inertia J_c, full car (Table 2)"),
    RP("vehicle.bogie_mass", bogie_mass, "kg", 3000.0, 1e5, "bogie mass M_t (Table 2)"),
    RP("vehicle.bogie_inertia", bogie_inertia, "kg m^2", 2710.0, 1e6, "bogie pitch inertia J_t (Table 2)"),
    RP("vehicle.wheelset_mass", wheelset_mass, "kg", 1400.0, 1e5, "wheelset mass M_w (Table 2)"),
    RP("vehicle.k_primary", k_primary, "N/m", 1.1e6, 1e10, "primary suspension stiffness K_z1 per wheelset (Table 2)"),
    R("vehicle.c_primary", c_primary, "N s/m", 1.2e4, 0.0, 1e9, "primary suspension damping C_z1 per wheelset (Table 2)"),
    RP("vehicle.k_secondary", k_secondary, "N/m", 8.0e5, 1e10, "secondary suspension stiffness K_z2 per bogie (Table 2)"),
    R("vehicle.c_secondary", c_secondary, "N s/m", 1.6e5, 0.0, 1e9, "secondary suspension damping C_z2 per bogie (Table 2)"),
    RP("vehicle.lc", half_bogie_spacing, "m", 9.0, 50.0, "half distance between bogie centres l_c (Table 2: 2 l_c = 18 m)"),
    RP("vehicle.lt", half_axle_spacing, "m", 1.2, 5.0, "half distance between the axles of a bogie l_t (Table 2: 2 l_t = 2.4 m)"),
    RP("vehicle.wheel_radius", wheel_radius, "m", 0.4575, 2.0, "wheel rolling radius, for the Hertz constant (TP)"),
    R("vehicle.gravity", gravity, "m/s^2", 9.81, 0.0, 100.0, "gravitational acceleration"),
    R("vehicle.wheel_load", wheel_load, "N", 0.0, 0.0, 1e7,
      "static load per wheel for kinds loads and wheelset; 0 = the car's static wheel load"),
    I("vehicle.n_loads", n_loads, 4, 1, 4, "number of constant loads (kind loads), spaced like the car's wheels"),
    I("vehicle.cars", cars, 1, 1, 16,
      "identical cars of the train (kinds car and loads; 8 or 16 for a CRH380A/AL set), uncoupled, one every "
      "vehicle.car_length; the window spans the whole train's passage"),
    /* 25.0 m: CRH380A-type intermediate car over couplers. Wikipedia "China Railway CRH380A" gives the
     * train lengths 203 m (8 cars) and 401.4 m (16 cars, CRH380AL); 401.4 m = 14 x 25.0 m + 2 x 25.7 m
     * with the CRH2/E2-family end cars of 25.7 m (docs/model.md, "Trains") */
    RP("vehicle.car_length", car_length, "m", 25.0, 500.0,
       "distance between the same axle of consecutive cars, the car's length over couplers (CRH380A intermediate "
       "car 25.0 m: CRH380AL 401.4 m = 14 x 25.0 + 2 x 25.7 m, Wikipedia); more than 2 lc + 2 lt when cars > 1"),

    /* rail */
    RP("rail.EI", rail_EI, "N m^2", 6.624e6, 1e10, "rail bending stiffness, CHN60: E = 2.059e11 Pa, I = 3.217e-5 m^4 (TP)"),
    RP("rail.mass", rail_mass, "kg/m", 60.64, 1e4, "rail mass per metre, CHN60 (TP)"),

    /* supports */
    RP("track.spacing", spacing, "m", 0.6, 5.0, "rail seat spacing (paper Sec. 5: fastener interval 0.6 m)"),
    I("track.layers", layers, 2, 1, 3,
      "support layers: 1 = rail on pads over rigid ground (paper Eq. 2-3); 2 = pads, slab share, CA mortar (default, TP); 3 = ballasted"),
    RP("track.pad_k", pad_k, "N/m", 6.0e7, 1e11, "rail pad / fastener stiffness per rail seat (TP: Zhai-type fastener)"),
    R("track.pad_c", pad_c, "N s/m", 5.0e4, 0.0, 1e9, "rail pad damping per rail seat (TP)"),
    RP("track.mass1", mass1, "kg", 382.5, 1e6, "mass under the pad per rail seat: CRTS II slab 637.5 kg/m x 0.6 m (TP), or half sleeper"),
    RP("track.k2", k2, "N/m", 6.0e8, 1e12, "layer under mass1 per rail seat: CA mortar + base, 1e9 N/m per m x 0.6 m (TP)"),
    R("track.c2", c2, "N s/m", 4.98e4, 0.0, 1e10, "damping of the layer under mass1 per rail seat: 8.3e4 N s/m per m x 0.6 m (TP)"),
    RP("track.mass2", mass2, "kg", 531.4, 1e6, "second mass per rail seat (layers = 3; ballast 531.4 kg, Zhai 2004)"),
    RP("track.k3", k3, "N/m", 7.75e7, 1e12, "layer under mass2 per rail seat (layers = 3; subgrade 77.5 MN/m, Zhai 2004)"),
    R("track.c3", c3, "N s/m", 3.115e4, 0.0, 1e10, "damping of the layer under mass2 (layers = 3; 31.15 kN s/m, Zhai 2004)"),
    I("track.elements_per_bay", elements_per_bay, 4, 1, 40, "rail beam elements per support bay (convergence: tests/solve)"),
    R("track.end_margin", end_margin, "m", 6.0, 0.0, 500.0, "rail length beyond the extreme wheel positions at each end"),
    E("track.rail", rail, rail_names, 3, 2,
      "what a Newmark step carries. full: every bay from the start to the end of the travel; sliding: the bays from "
      "the wake length behind the last wheel to the front length ahead of the first (set by the decay of the "
      "track's free bending waves in the train's frame to 5e-3, at least end_margin) and, while the window is open, "
      "within end_margin of the observation point (clamped beyond; cost linear in the duration); auto: sliding where "
      "its train range is at most 80 % of the full rail (long runs, trains), else full (docs/model.md)"),

    /* contact */
    E("contact.law", contact_law, contact_names, 2, 0,
      "linear: Hertz spring linearised at the static load (paper Eq. 4); hertz: P = (delta/G)^1.5; both lose contact at zero force"),
    R("contact.G", hertz_G, "m/N^(2/3)", 0.0, 0.0, 1e-5, "Hertz constant; 0 = Zhai's cone tread 4.57e-8 R^-0.149 (TP)"),
    R("contact.k", contact_k, "N/m", 0.0, 0.0, 1e12, "linear contact stiffness; 0 = 1.5 P0^(1/3) / G at the static wheel load P0 (TP)"),

    /* irregularity */
    E("irregularity.kind", irr_kind, irr_names, 9, 4,
      "track irregularity: none, harmonic, dip, bump, german_low, german_high, chinese (TB/T 3352-2014), fra6 (US FRA class 6), csv"),
    R("irregularity.amplitude", irr_amplitude, "m", 1e-4, 0.0, 0.1, "harmonic amplitude, or the depth (dip) / height (bump)"),
    RP("irregularity.wavelength", irr_wavelength, "m", 1.0, 1000.0, "harmonic wavelength, or the length of the dip/bump"),
    R("irregularity.position", irr_position, "m", 0.0, -1000.0, 1000.0, "dip/bump centre, relative to the observation point"),
    RP("irregularity.lambda_min", irr_lambda_min, "m", 1.0, 1000.0, "shortest wavelength of a random sample (TP: German band 1-80 m)"),
    RP("irregularity.lambda_max", irr_lambda_max, "m", 80.0, 10000.0, "longest wavelength of a random sample"),
    R("irregularity.scale", irr_scale, "1", 1.0, 0.0, 1000.0, "factor applied to random and csv irregularity"),
    I("irregularity.seed", irr_seed, 1, 0, 2147483647, "seed of the random sample (same seed, same sample)"),
    IA("irregularity.components", irr_components, 8, 1000000,
       "cosine components of a random sample (log-spaced in wavenumber); auto (= 0, the default): 1024, or for a "
       "track too long for 1024 the smallest 1024 x 2^k that covers it (8 cars: 2048; the sample then depends on the "
       "track's length); a number: exactly that many (at least what the track needs)"),
    {"irregularity.file", EEH_PT_PATH, OFF(irr_file), "-", 0, 0, 0, 0, NULL,
     "CSV of x (m, along the track, observation point at x = 0) and r (m) for kind csv"},

    /* solver */
    E("solver.integrator", integrator, int_names, 2, 0,
      "newmark: Newmark-beta (paper Sec. 2.3); cvode: SUNDIALS CVODE BDF, Newton with the exact Newton-matrix solve"),
    RP("solver.dt", dt, "s", 1e-4, 1e-2, "Newmark time step; output interval of CVODE; at most 1/12 of the period of the wheel-on-contact "
      "frequency, the support passing / shortest irregularity wavelength and the lever's first mode (docs/model.md)"),
    RP("solver.beta", newmark_beta, "1", 0.25, 0.5, "Newmark beta (0.25 = average acceleration, unconditionally stable)"),
    R("solver.gamma", newmark_gamma, "1", 0.5, 0.5, 1.0, "Newmark gamma (0.5 = no numerical damping)"),
    RP("solver.rtol", rtol, "1", 1e-4, 0.1, "CVODE relative tolerance"),
    RP("solver.atol", atol, "m", 1e-8, 1.0, "CVODE absolute tolerance on displacements (velocities: atol x 1000 1/s)"),
    R("solver.duration", duration, "s", 0.0, 0.0, 1000.0,
      "simulated time; 0 = from the start position until the last wheel leaves the window (required when speed = 0); "
      "at most 1e7 steps of solver.dt"),
    R("solver.max_memory", max_memory, "B", 4e9, 1e6, 1e15,
      "largest memory a run's recorded trace may take (channels x samples x 8 B, allocated in doubling blocks); a "
      "longer or wider run is refused before it starts, naming what it needs (docs/model.md, run length)"),

    /* observation */
    R("observe.offset", obs_offset, "m", 0.3, 0.0, 5.0,
      "observation point (= harvester position) past a support; 0.3 m = mid-bay; must be < track.spacing"),
    R("observe.window_margin", window_margin, "m", 3.0, 0.0, 500.0,
      "window: from the first wheel this far before the point to the last wheel this far past it"),
    R("observe.run_in", run_in, "m", 6.0, 0.0, 500.0, "travel before the window opens (start-up transient decays)"),

    /* lever */
    E("eeh.mount", mount, mount_names, 3, 1,
      "none: no harvester; lever: harvester on the far end of the elastic lever; rail: harvester directly on the rail (PAF reference)"),
    E("eeh.coupling", coupling, coupling_names, 2, 0,
      "two_way: lever in the coupled system; one_way: lever driven by the recorded rail motion of a track-only run"),
    E("eeh.oneway_method", oneway_method, ow_method_names, 3, 2,
      "how a one-way lever run is solved: fast: Newmark's same recursion stepped on the lever's band (agrees with "
      "time to round-off, <= 1e-9 relative in every figure; 0.73x the CPU time of a one-way design on the default "
      "lever, docs/eeh-coupling.md); time: the general Newmark integrator (the reference); auto: fast where it "
      "applies (a linear lever: harvester.circuit = resistive, no harvester.stroke_limit, solver.beta >= "
      "solver.gamma / 2), else time; fast where it does not apply is refused. Default time: the committed "
      "results stay the time path's (a search on a flat objective can take another path at round-off)"),
    R("lever.ratio", lever_ratio, "1", 10.0, 0.1, 50.0, "leverage ratio r_l = l_a / l_b (paper Sec. 2.4)"),
    RP("lever.EI", lever_EI, "N m^2", 1.29e4, 1e12, "lever bending stiffness E_l I_l (paper Fig. 10b optimum 1.29e4)"),
    RP("lever.mass", lever_mass, "kg/m", 5.0, 1e4, "lever mass per metre m_l (TP: reduced-model starting value)"),
    RP("lever.lb", lever_lb, "m", 0.085, 10.0, "near arm l_b, rail to hinge; l_a = r_l l_b (TP, MN)"),
    R("lever.loss_factor", lever_loss, "1", 0.01, 0.0, 1.0, "structural loss factor; viscous equivalent at the first lever mode (TP)"),
    R("lever.tip_mass", lever_tip_mass, "kg", 0.0, 0.0, 1000.0, "harvester moving part carried at the far end"),
    I("lever.elements", lever_elements, 16, 4, 400, "lever beam elements (at least 2 on the near arm)"),
    R("lever.k_connection", lever_k_conn, "N/m", 0.0, 0.0, 1e14, "rail-lever connection stiffness; 0 = rigid"),
    R("lever.E", lever_E, "Pa", 0.0, 0.0, 1e13, "lever material modulus; > 0 = lever given by section (EI, m_l from E, density, width, height)"),
    RP("lever.density", lever_density, "kg/m^3", 7850.0, 1e5, "lever material density (section form)"),
    RP("lever.width", lever_width, "m", 0.05, 10.0, "lever section width (section form)"),
    RP("lever.height", lever_height, "m", 0.01, 10.0, "lever section height in the bending direction (section form)"),
    R("lever.section_modulus", lever_section_modulus, "m^3", 0.0, 0.0, 1.0,
      "section modulus W = I / c of a lever given by lever.EI and lever.mass, for the bending stress M / W (0 = not "
      "given: no stress or fatigue figures); the section form (lever.E > 0) has W = width height^2 / 6"),
    E("lever.material", lever_material, material_names, 4, 0,
      "S-N curve of the fatigue figures (fatigue_damage, damage_per_day, life_years; needs a stress: section form or "
      "lever.section_modulus). steel: EN 1993-1-9 detail category 160 (rolled plate and flat, Table 8.1), m = 3, "
      "ds_c = 160 MPa at 2e6 cycles, endurance limit ds_D = (2/5)^(1/3) ds_c = 117.9 MPa at 5e6 (Sec. 7.1); "
      "aluminium: EN 1999-1-3 detail category 140-7 (extruded or rolled base material, Annex J), m = 7, ds_c = 140 MPa, "
      "ds_D = (2/5)^(1/7) ds_c = 122.8 MPa; custom: lever.sn_m, lever.sn_dsigma_c, lever.sn_limit; none: no fatigue"),
    R("lever.sn_m", sn_m, "1", 3.0, 1.0, 30.0, "Basquin exponent m of the custom S-N curve N = (C / ds)^m (lever.material = custom)"),
    RP("lever.sn_dsigma_c", sn_dsigma_c, "Pa", 160e6, 1e10,
       "reference stress range ds_c at 2e6 cycles of the custom S-N curve (the codes' detail category): "
       "C = ds_c (2e6)^(1/m) (lever.material = custom)"),
    R("lever.sn_limit", sn_limit, "Pa", 117.9e6, 0.0, 1e10,
      "endurance limit of the custom S-N curve: stress ranges below it do no damage (lever.material = custom)"),

    /* harvester */
    R("harvester.Cl", Cl, "N s/m", 100.0, 0.0, 1e7, "equivalent electromagnetic damping C_l (paper Eq. 15); ignored when harvester.Bl > 0"),
    R("harvester.Bl", Bl, "N/A", 0.0, 0.0, 1e5, "flux-linkage coefficient B l (per turn x turns); > 0 = physical harvester"),
    RP("harvester.R_internal", R_internal, "ohm", 1.0, 1e9, "coil resistance R_i"),
    RP("harvester.R_load", R_load, "ohm", 1.0, 1e9, "load resistance R_l"),
    R("harvester.L", inductance, "H", 0.0, 0.0, 100.0, "coil inductance L; > 0 makes the current a state (paper Eq. 7)"),
    R("harvester.k", harvester_k, "N/m", 0.0, 0.0, 1e9,
      "suspension spring between the far end (magnet) and the coil, the magnetic spring of the paper's Sec. 3 device "
      "(0 = none); it adds about r_l^2 k of static stiffness to the rail at the EEH (rigid lever), the mechanism the "
      "paper gives for the force increase of Fig. 12; eeh.mount = rail: k between rail and coil"),
    E("harvester.circuit", circuit, circuit_names, 2, 0,
      "resistive: the coil feeds harvester.R_load (paper Eq. 14-16); bridge: a full-wave diode bridge into "
      "harvester.storage (needs harvester.Bl > 0, harvester.L > 0, eeh.mount = lever, solver.integrator = newmark; "
      "the coil current and its force B l i are integrated with the lever, docs/model.md \"Rectifier\")"),
    R("harvester.diode_vf", diode_vf, "V", 0.3, 0.0, 10.0,
      "forward drop of each bridge diode (two conduct at a time), used when harvester.diode_is = 0 (0.3 V: a Schottky "
      "rectifier at ~1 A)"),
    R("harvester.diode_is", diode_is, "A", 0.0, 0.0, 1.0,
      "Shockley saturation current of each bridge diode; > 0: V_d = n V_T ln(1 + i / I_s), V_T = 25.85 mV (300 K), "
      "instead of harvester.diode_vf"),
    RP("harvester.diode_n", diode_n, "1", 1.0, 10.0, "Shockley ideality factor n of the bridge diodes"),
    E("harvester.storage", storage, storage_names, 2, 0,
      "what the bridge charges: capacitor (store_C, store_V0, store_R_leak) or battery (store_V, store_R)"),
    RP("harvester.store_C", store_C, "F", 0.1, 1e4, "storage capacitance (harvester.storage = capacitor)"),
    R("harvester.store_V0", store_V0, "V", 0.0, 0.0, 1000.0, "capacitor voltage at the start of the run"),
    RP("harvester.store_R_leak", store_R_leak, "ohm", 1e9, 1e15,
       "capacitor leakage resistance (self-discharge; a load drawing from the store is part of it)"),
    R("harvester.store_V", store_V, "V", 3.6, 0.0, 1000.0, "battery voltage (harvester.storage = battery; a Li-ion cell 3.6 V)"),
    R("harvester.store_R", store_R, "ohm", 0.1, 0.0, 1e6, "battery internal resistance"),
    R("harvester.stroke_limit", stroke_limit, "m", 0.0, 0.0, 1.0,
      "end stops of the coil's travel: a bilateral contact when |far end - coil| > stroke_limit, force "
      "-stop_k (|z| - limit) - stop_c z' towards the centre, never pulling (0 = no stops; eeh.mount = lever, "
      "solver.integrator = newmark)"),
    R("harvester.stop_k", stop_k, "N/m", 1e6, 0.0, 1e12, "end-stop contact stiffness (harvester.stroke_limit > 0)"),
    R("harvester.stop_c", stop_c, "N s/m", 0.0, 0.0, 1e9,
      "end-stop contact damping, acting only in contact and never pulling the far end into the stop "
      "(harvester.stroke_limit > 0)"),

    /* the sensor node */
    R("node.measurement_energy", node_measurement_energy, "J", 0.0, 0.0, 1e6,
      "energy of one measurement of the sensor node the harvester feeds (sense, process, radio); > 0 gives the "
      "study figure measurements_per_day (0 = none)"),
    R("node.standby_power", node_standby_power, "W", 0.0, 0.0, 1e3,
      "the node's standby power, drawn all day; measurements_per_day = (daily energy - 86400 s x this) / "
      "node.measurement_energy"),

    /* arrays of harvesters */
    I("eeh.count", eeh_count, 1, 1, EEH_MAX_EEH,
      "harvesters (each a full lever + harvester, all alike) at eeh.pitch from the observation point onwards, two-way "
      "coupled through the track; with eeh.positions: 1 or the number of positions"),
    R("eeh.pitch", eeh_pitch, "m", 0.0, 0.0, 100.0,
      "distance between neighbouring harvesters of an array; 0 = track.spacing (paper Sec. 5: one EEH per fastener, "
      "0.6 m)"),
    {"eeh.positions", EEH_PT_LIST, OFF(eeh_positions), "m", 0, 0.0, 200.0, 0, NULL,
     "harvester positions as offsets from the observation point, ascending, the first 0 (e.g. '0, 0.6, 30'); "
     "empty = eeh.count at eeh.pitch"},

    /* shaker */
    RP("shaker.mass", shaker_mass, "kg", 0.02, 100.0, "floating magnet mass"),
    RP("shaker.k", shaker_k, "N/m", 40.0, 1e8, "linearised magnetic spring stiffness"),
    R("shaker.k3", shaker_k3, "N/m^3", 0.0, -1e12, 1e12, "cubic magnetic spring term (0 = linear)"),
    R("shaker.c", shaker_c, "N s/m", 0.05, 0.0, 1e6, "mechanical damping of the magnet"),
    RP("shaker.frequency", shaker_frequency, "Hz", 10.0, 1e4, "base excitation frequency (paper Sec. 3: 10 Hz)"),
    R("shaker.amplitude", shaker_amplitude, "m", 0.004, 0.0, 0.1, "base displacement amplitude (paper Sec. 3: 4-16 mm)"),
    RP("shaker.cycles", shaker_cycles, "1", 60.0, 1e5, "excitation cycles simulated (the last 10 give the steady state)"),
};

/* Aliases: a second name and unit for a parameter of the table (railway
 * users think in km/h). */
static const eeh_param_alias aliases[] = {
    {"vehicle.speed_kmh", "vehicle.speed", "km/h", 3.6,
     "train speed, in km/h; sets vehicle.speed = value / 3.6 m/s (an alias: no value of its own)"},
};

/* What the docs above cite. */
static const eeh_param_source sources[] = {
    {"Table 2", "paper Table 2: Zhai's standard high-speed car (CRH2 class), full-car values (docs/track-parameters.md)"},
    {"TP", "docs/track-parameters.md: the default track, rail and lever parameters and their published sources"},
    {"MN", "docs/model-notes.md: how the paper's equations are read (lever arms, boundary conditions)"},
    {"Wikipedia", "the English Wikipedia article named, e.g. \"China Railway CRH380A\" (train lengths of the CRH380A/AL sets; docs/model.md, Trains)"},
    {"EN 1993-1-9", "Eurocode 3: Design of steel structures, Part 1-9: Fatigue (2005): S-N curves by detail category (Sec. 7.1, Fig. 7.1, Table 8.1)"},
    {"EN 1999-1-3", "Eurocode 9: Design of aluminium structures, Part 1-3: Structures susceptible to fatigue (2007): detail categories (Annex J)"},
    {"Zhai 2004", "Zhai, Wang & Lin, J. Sound Vib. 270 (2004): ballasted track parameters"},
    {"Sec., Eq., Fig.", "section, equation, figure of the paper (Wang et al. 2019, J. Vibroengineering; docs/paper-targets.md)"},
};

const eeh_param_info *eeh_param_table(size_t *count)
{
    if (count) *count = sizeof table / sizeof table[0];
    return table;
}

const eeh_param_alias *eeh_param_aliases(size_t *count)
{
    if (count) *count = sizeof aliases / sizeof aliases[0];
    return aliases;
}

const eeh_param_alias *eeh_param_alias_find(const char *key)
{
    for (size_t i = 0; key && i < sizeof aliases / sizeof aliases[0]; i++)
        if (strcmp(aliases[i].key, key) == 0) return &aliases[i];
    return NULL;
}

const eeh_param_source *eeh_param_sources(size_t *count)
{
    if (count) *count = sizeof sources / sizeof sources[0];
    return sources;
}

const eeh_param_info *eeh_param_find(const char *key)
{
    if (!key) return NULL;
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i].key, key) == 0) return &table[i];
    const eeh_param_alias *a = eeh_param_alias_find(key);
    return a ? eeh_param_find(a->target) : NULL;
}

int eeh_param_same(const char *a, const char *b)
{
    const eeh_param_info *x = eeh_param_find(a);
    return x && x == eeh_param_find(b);
}

const char *eeh_param_unit(const char *key)
{
    const eeh_param_alias *a = eeh_param_alias_find(key);
    if (a) return a->unit;
    const eeh_param_info *in = eeh_param_find(key);
    return in ? in->unit : "";
}
