/* Vehicle topologies (paper Fig. 1b, Table 2): the 12-DOF two-axle vehicle
 * (truck, bus, car), the quarter car and the moving force, each a const
 * table entry building the matrices from its parameter file. Equations:
 * docs/model.md, "Vehicles". */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vehicle/vehicle_impl.h"
#include "wvbi/rng.h"

typedef struct build_ctx {
  const wvbi_vehicle_params *p;
  const char *path;
  wvbi_error *err;
  int failed;
} build_ctx;

/* The physical range of every parameter of a vehicle file (docs/vehicles.md):
 * wide enough for anything from a car to a heavy goods vehicle, narrow enough
 * that an absurd value (a typo, 1e300) is refused before it reaches the dynamics. */
typedef struct param_range {
  const char *key;
  double lo, hi;
} param_range;

static const param_range ranges[] = {
    {"body_mass_kg", 10, 1e5},
    {"pitch_inertia_kgm2", 1, 1e7},
    {"roll_inertia_kgm2", 1, 1e7},
    {"front_wheel_mass_kg", 1, 1e4},
    {"rear_wheel_mass_kg", 1, 1e4},
    {"front_axle_m", 0.1, 30},
    {"rear_axle_m", 0.1, 30},
    {"half_track_m", 0.2, 2.5},
    {"suspension_height_m", 0, 5},
    {"upper_vertical_stiffness_n_m", 1e2, 1e9},
    {"upper_lateral_stiffness_n_m", 1e2, 1e9},
    {"front_upper_damping_ns_m", 0, 1e7},
    {"rear_upper_damping_ns_m", 0, 1e7},
    {"tyre_vertical_stiffness_n_m", 1e3, 1e9},
    {"tyre_lateral_stiffness_n_m", 1e3, 1e9},
    {"tyre_damping_ns_m", 0, 1e7},
    {"mass_kg", 1, 1e5},
    {"stiffness_n_m", 1e2, 1e9},
    {"damping_ns_m", 0, 1e7},
    {"force_n", 1, 1e7},
    {"reference_area_m2", 0, 200},
    {"reference_height_m", 0.1, 20},
    {"driver_ahead_m", -30, 30},
    {"driver_across_m", -5, 5},
    {"wheel_radius_m", 0, 1.5},
    {"length_m", 0, 40},
    {"wheel_height_m", 0, 5},
};

static const param_range *range_of(const char *key) {
  for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++)
    if (strcmp(ranges[i].key, key) == 0) return &ranges[i];
  return NULL;
}

/* Records a value out of its physical range. */
static int in_range(build_ctx *c, double v, const char *key) {
  const param_range *r = range_of(key);
  if (!isfinite(v) || (r && (v < r->lo || v > r->hi))) {
    c->failed =
        r ? wvbi_error_set(c->err, WVBI_EINPUT, "%s: %s: expected a value in [%g, %g] (a physical range), found %g",
                           c->path, key, r->lo, r->hi, v)
          : wvbi_error_set(c->err, WVBI_EINPUT, "%s: %s: expected a finite value, found %g", c->path, key, v);
    return 0;
  }
  return 1;
}

/* A required parameter; records a missing, non-positive or out-of-range one. */
static double need(build_ctx *c, const double *v, const char *key, int allow_zero) {
  if (c->failed) return 0.0;
  if (!v) {
    c->failed = wvbi_error_set(c->err, WVBI_EINPUT, "%s: %s: required key is missing", c->path, key);
    return 0.0;
  }
  if (!isfinite(*v) || *v < 0 || (!allow_zero && *v == 0)) {
    c->failed = wvbi_error_set(c->err, WVBI_EINPUT, "%s: %s: expected a value %s 0, found %g", c->path, key,
                               allow_zero ? ">=" : ">", *v);
    return 0.0;
  }
  return in_range(c, *v, key) ? *v : 0.0;
}

/* An optional parameter with its default. */
static double opt(build_ctx *c, const double *v, const char *key, double def) {
  if (c->failed || !v) return def;
  return in_range(c, *v, key) ? *v : def;
}

/* K += k u u^T for a spring whose elongation is u . q (u sparse: n_u entries). */
static void add_spring(double *K, size_t n, double k, const int *idx, const double *u, int n_u) {
  for (int a = 0; a < n_u; a++)
    for (int b = 0; b < n_u; b++) K[(size_t)idx[a] + (size_t)idx[b] * n] += k * u[a] * u[b];
}

static void common(build_ctx *c, wvbi_vehicle_model *m) {
  const wvbi_vehicle_params *p = c->p;
  m->area = opt(c, p->area, "reference_area_m2", 0.0);
  m->ref_height = opt(c, p->ref_height, "reference_height_m", 1.0);
  m->driver_ahead = opt(c, p->driver_ahead, "driver_ahead_m", 0.0);
  m->driver_across = opt(c, p->driver_across, "driver_across_m", 0.0);
  m->wheel_radius = opt(c, p->wheel_radius, "wheel_radius_m", 0.0);
  m->length = opt(c, p->length, "length_m", 0.0);
}

/* 12 DOF: body lateral y, vertical z, roll (about +x), pitch (nose up), then the
 * lateral and vertical DOFs of wheels 1 front-leeward, 2 front-windward,
 * 3 rear-leeward, 4 rear-windward. */
static int build_twelve(const void *params, const char *path, wvbi_vehicle_model *m, wvbi_error *err) {
  const wvbi_vehicle_params *p = params;
  build_ctx c = {p, path, err, 0};
  const double mb = need(&c, p->body_mass, "body_mass_kg", 0), Ip = need(&c, p->pitch_inertia, "pitch_inertia_kgm2", 0);
  const double Ir = need(&c, p->roll_inertia, "roll_inertia_kgm2", 0);
  const double mwf = need(&c, p->front_wheel_mass, "front_wheel_mass_kg", 0),
               mwr = need(&c, p->rear_wheel_mass, "rear_wheel_mass_kg", 0);
  const double a1 = need(&c, p->front_axle, "front_axle_m", 0), a2 = need(&c, p->rear_axle, "rear_axle_m", 0);
  const double b = need(&c, p->half_track, "half_track_m", 0),
               h1 = need(&c, p->suspension_height, "suspension_height_m", 1);
  (void)opt(&c, p->wheel_height, "wheel_height_m", 0.0); /* informative: checked, not used */
  const double kuz = need(&c, p->k_uz, "upper_vertical_stiffness_n_m", 0),
               kuy = need(&c, p->k_uy, "upper_lateral_stiffness_n_m", 0);
  const double cuf = need(&c, p->c_u_front, "front_upper_damping_ns_m", 1),
               cur = need(&c, p->c_u_rear, "rear_upper_damping_ns_m", 1);
  const double klz = need(&c, p->k_lz, "tyre_vertical_stiffness_n_m", 0),
               kly = need(&c, p->k_ly, "tyre_lateral_stiffness_n_m", 0);
  const double cl = need(&c, p->c_l, "tyre_damping_ns_m", 1);
  if (c.failed) return c.failed;
  common(&c, m);
  if (c.failed) return c.failed;
  double mb_ = mb, Ir_ = Ir, Ip_ = Ip, h1_ = h1;
  if (m->variant >= 0) {
    /* the payload on the body (docs/vehicles.md, "Variants"): mass mp at hp above
     * the body's centroid, a uniform block l x w x d. The centroid rises by
     * D = mp hp / (mb + mp); both parts' inertias about it by the parallel axes. */
    const wvbi_vehicle_variant *v = &m->variants[m->variant];
    const double mp = v->payload, hp = v->payload_height, D = mp * hp / (mb + mp);
    const double l = v->payload_size[0], w = v->payload_size[1], d = v->payload_size[2];
    mb_ = mb + mp;
    Ir_ = Ir + mb * D * D + mp * ((w * w + d * d) / 12.0 + (hp - D) * (hp - D));
    Ip_ = Ip + mb * D * D + mp * ((l * l + d * d) / 12.0 + (hp - D) * (hp - D));
    h1_ = h1 + D; /* the lateral suspension stays where it is: further below the centroid */
    m->cg_shift = D;
    if (v->area > 0) m->area = v->area;
  }
  const size_t n = 12;
  m->n_dof = n;
  m->dof_y = 0;
  m->dof_z = 1;
  m->dof_roll = 2;
  m->dof_pitch = 3;
  m->M[0] = mb_;
  m->M[1 + n] = mb_;
  m->M[2 + 2 * n] = Ir_;
  m->M[3 + 3 * n] = Ip_;
  const double xi[4] = {a1, a1, -a2, -a2}, eta[4] = {b, -b, b, -b}, mw[4] = {mwf, mwf, mwr, mwr};
  const double cu[4] = {cuf, cuf, cur, cur};
  const double axle_share[4] = {a2 / (a1 + a2), a2 / (a1 + a2), a1 / (a1 + a2), a1 / (a1 + a2)};
  m->n_contacts = 4;
  m->mass = mb_;
  for (int w = 0; w < 4; w++) {
    const int iy = 4 + w, iz = 8 + w;
    m->M[iy + iy * n] = mw[w];
    m->M[iz + iz * n] = mw[w];
    m->mass += mw[w];
    /* upper vertical: elongation z + xi pitch + eta roll - z_w */
    const int vi[4] = {1, 3, 2, iz};
    const double vu[4] = {1.0, xi[w], eta[w], -1.0};
    add_spring(m->K, n, kuz, vi, vu, 4);
    add_spring(m->C, n, cu[w], vi, vu, 4);
    /* upper lateral at h1 below the centroid: y + h1 roll - y_w */
    const int li[3] = {0, 2, iy};
    const double lu[3] = {1.0, h1_, -1.0};
    add_spring(m->K, n, kuy, li, lu, 3);
    add_spring(m->C, n, cu[w], li, lu, 3);
    /* tyres to the road */
    m->K[iz + iz * n] += klz;
    m->C[iz + iz * n] += cl;
    m->K[iy + iy * n] += kly;
    m->C[iy + iy * n] += cl;
    m->contact[w] = (wvbi_contact_def){xi[w], eta[w], eta[w] > 0, iz, klz,
                                       cl,    iy,     kly,        cl, (mb_ * axle_share[w] / 2.0 + mw[w]) * WVBI_G};
  }
  m->half_track = b;
  return WVBI_OK;
}

static int build_quarter(const void *params, const char *path, wvbi_vehicle_model *m, wvbi_error *err) {
  const wvbi_vehicle_params *p = params;
  build_ctx c = {p, path, err, 0};
  const double mass = need(&c, p->mass, "mass_kg", 0), k = need(&c, p->stiffness, "stiffness_n_m", 0);
  const double cc = need(&c, p->damping, "damping_ns_m", 1);
  if (c.failed) return c.failed;
  common(&c, m);
  if (c.failed) return c.failed;
  m->n_dof = 1;
  m->dof_y = -1;
  m->dof_z = 0;
  m->dof_roll = -1;
  m->dof_pitch = -1;
  m->M[0] = mass;
  m->K[0] = k;
  m->C[0] = cc;
  m->mass = mass;
  m->n_contacts = 1;
  m->contact[0] = (wvbi_contact_def){0.0, 0.0, 1, 0, k, cc, -1, 0.0, 0.0, mass * WVBI_G};
  return WVBI_OK;
}

static int build_force(const void *params, const char *path, wvbi_vehicle_model *m, wvbi_error *err) {
  const wvbi_vehicle_params *p = params;
  build_ctx c = {p, path, err, 0};
  double force = 0.0;
  if (p->force)
    force = need(&c, p->force, "force_n", 0);
  else
    force = need(&c, p->mass, "mass_kg", 0) * WVBI_G;
  if (c.failed) return c.failed;
  common(&c, m);
  if (c.failed) return c.failed;
  m->n_dof = 0;
  m->dof_y = m->dof_z = m->dof_roll = m->dof_pitch = -1;
  m->mass = force / WVBI_G;
  m->n_contacts = 1;
  m->contact[0] = (wvbi_contact_def){0.0, 0.0, 1, -1, 0.0, 0.0, -1, 0.0, 0.0, force};
  return WVBI_OK;
}

static const wvbi_vehicle_topology topologies[] = {
    {"twelve-dof", build_twelve},
    {"quarter-car", build_quarter},
    {"moving-force", build_force},
};

/* An error "FILE: KEY...: message" about a key the file has: "FILE:LINE:COL: KEY...", as in scenario files.
 */
static void locate(const wvbi_io_yaml_keys *keys, const char *path, wvbi_error *err) {
  char shown[WVBI_CORE_WORD_MAX + 8]; /* "FILE:" as the message shows it: a long path shortened */
  const size_t n = wvbi_core_format_message(shown, sizeof shown, "%s:", path);
  if (!err || n + 1 >= sizeof shown || strncmp(err->msg, shown, n) != 0 || err->msg[n] != ' ') return;
  const char *key = err->msg + n + 1;
  int line = 0, col = 0;
  if (!wvbi_io_yaml_find(keys, key, strcspn(key, ": "), &line, &col)) return;
  char rest[sizeof err->msg];
  snprintf(rest, sizeof rest, "%s", key);
  wvbi_error_set(err, err->status, "%s:%d:%d: %s", path, line, col, rest);
}

/* The variants of a vehicle file, checked (docs/vehicles.md, "Variants"). */
static int load_variants(const wvbi_vehicle_params *p, const char *path, wvbi_vehicle_model *m, wvbi_error *err) {
  double sum = 0;
  for (unsigned i = 0; i < p->variants_count; i++) {
    const wvbi_vehicle_variant_params *r = &p->variants[i];
    wvbi_vehicle_variant *v = &m->variants[i];
    snprintf(v->name, sizeof v->name, "%s", r->name);
    v->probability = r->probability;
    v->payload = r->payload_kg ? *r->payload_kg : 0.0;
    v->payload_height = r->payload_height_m ? *r->payload_height_m : 0.0;
    v->payload_size[0] = r->payload_length_m ? *r->payload_length_m : 0.0;
    v->payload_size[1] = r->payload_width_m ? *r->payload_width_m : 0.0;
    v->payload_size[2] = r->payload_depth_m ? *r->payload_depth_m : 0.0;
    v->area = r->reference_area_m2 ? *r->reference_area_m2 : 0.0;
    const char *bad = NULL;
    if (!(v->probability > 0 && v->probability <= 1))
      bad = "probability: expected a value in (0, 1]";
    else if (!(v->payload >= 0 && v->payload <= 1e5))
      bad = "payload_kg: expected a value in [0, 1e5]";
    else if (!(fabs(v->payload_height) <= 5))
      bad = "payload_height_m: expected a value in [-5, 5]";
    else if (!(v->payload_size[0] >= 0 && v->payload_size[0] <= 30 && v->payload_size[1] >= 0 &&
               v->payload_size[1] <= 5 && v->payload_size[2] >= 0 && v->payload_size[2] <= 5))
      bad = "payload_length_m, payload_width_m, payload_depth_m: expected values in [0, 30], [0, 5], [0, 5]";
    else if (r->reference_area_m2 && !(v->area > 0 && v->area <= 200))
      bad = "reference_area_m2: expected a value in (0, 200]";
    if (bad) return wvbi_error_set(err, WVBI_EINPUT, "%s: variants[%u] (%s): %s", path, i, v->name, bad);
    for (unsigned j = 0; j < i; j++)
      if (strcmp(m->variants[j].name, v->name) == 0)
        return wvbi_error_set(err, WVBI_EINPUT, "%s: variants[%u]: the name %s is taken by variants[%u]", path, i,
                              v->name, j);
    sum += v->probability;
  }
  if (p->variants_count && fabs(sum - 1) > 1e-6)
    return wvbi_error_set(err, WVBI_EINPUT, "%s: variants: expected probabilities summing to 1, found %.9g", path, sum);
  m->n_variants = p->variants_count;
  return WVBI_OK;
}

int wvbi_vehicle_variant_pick(const wvbi_vehicle_model *m, double u) {
  if (!m->n_variants) return -1;
  double acc = 0;
  for (size_t i = 0; i + 1 < m->n_variants; i++) {
    acc += m->variants[i].probability;
    if (u < acc) return (int)i;
  }
  return (int)m->n_variants - 1;
}

double wvbi_vehicle_variant_uniform(uint64_t seed, const char *id) {
  const wvbi_rng_key key = wvbi_core_rng_key_make(seed, WVBI_RNG_TRAFFIC, 0, wvbi_core_rng_hash_str(id));
  return wvbi_core_rng_uniform(key, 0x7661726961ull /* "varia" */, 0);
}

int wvbi_vehicle_model_load(const char *name_or_path, wvbi_vehicle_model *m, wvbi_error *err) {
  memset(m, 0, sizeof *m);
  m->variant = -1;
  /* "<name>@<variant>": the file's variant (an @ after the last /: a folder may hold one) */
  char want[32] = "";
  const char *at = strrchr(name_or_path, '@'), *slash = strrchr(name_or_path, '/');
  if (at && slash && at < slash) at = NULL;
  if (at && strlen(at + 1) >= sizeof want)
    return wvbi_error_set(err, WVBI_EINPUT, "vehicle model %s: a variant's name has at most %zu characters",
                          name_or_path, sizeof want - 1);
  if (at) snprintf(want, sizeof want, "%s", at + 1);
  const size_t len = at ? (size_t)(at - name_or_path) : strlen(name_or_path);
  const int is_file = len > 5 && strncmp(name_or_path + len - 5, ".yaml", 5) == 0;
  char path[sizeof m->file];
  const int n =
      is_file ? snprintf(path, sizeof path, "%.*s", (int)len, name_or_path)
              : snprintf(path, sizeof path, "%s/vehicles/%.*s.yaml", wvbi_core_data_dir(), (int)len, name_or_path);
  if (n < 0 || (size_t)n >= sizeof path)
    return wvbi_error_set(err, WVBI_EINPUT, "vehicle model: a file path of at most %zu characters (PATH_MAX), found %d",
                          sizeof path - 1, n);
  memcpy(m->file, path, (size_t)n + 1);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  if (strlen(base) - 5 > 255)
    return wvbi_error_set(err, WVBI_EINPUT, "vehicle model %s: a file name of at most 255 characters (with .yaml)",
                          path);
  snprintf(m->name, sizeof m->name, "%.*s", (int)(strlen(base) - 5), base);
  wvbi_vehicle_params *p = NULL;
  wvbi_io_yaml_keys *keys = NULL;
  int rc = wvbi_vehicle_params_load(path, &p, &keys, err);
  if (rc) {
    if (access(path, R_OK) != 0)
      wvbi_error_set(err, WVBI_EINPUT, "unknown vehicle model '%.*s': no file %s", (int)len, name_or_path, path);
    return rc;
  }
  const wvbi_vehicle_topology *t = NULL;
  for (size_t i = 0; i < sizeof topologies / sizeof topologies[0]; i++)
    if (strcmp(p->topology, topologies[i].name) == 0) t = &topologies[i];
  if (!t) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: topology: expected twelve-dof, quarter-car or moving-force, found '%s'",
                        path, p->topology);
    goto done;
  }
  snprintf(m->topology, sizeof m->topology, "%s", t->name);
  if ((rc = load_variants(p, path, m, err))) goto done;
  if (m->n_variants && t->build != build_twelve) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: variants: only twelve-dof vehicles carry a payload", path);
    goto done;
  }
  if (at) {
    for (size_t i = 0; i < m->n_variants; i++)
      if (strcmp(m->variants[i].name, want) == 0) m->variant = (int)i;
    if (m->variant < 0) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: no variant '%s' (vehicle model %s@%s)", path, want, m->name, want);
      goto done;
    }
    char full[sizeof m->name + sizeof want + 1];
    snprintf(full, sizeof full, "%s@%s", m->name, want);
    if (strlen(full) >= sizeof m->name) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s: vehicle model %s: name and variant longer than %zu characters", path,
                          full, sizeof m->name - 1);
      goto done;
    }
    memcpy(m->name, full, strlen(full) + 1);
  }
  rc = t->build(p, path, m, err);
  if (rc) goto done;
  if (p->aero) {
    char *dir = wvbi_core_dirname(path);
    char *apath = wvbi_core_path_join(dir, p->aero);
    rc = wvbi_vehicle_aero_load(apath, &m->aero, err);
    /* the vehicle file and its key first: the table may lie anywhere */
    if (rc && err) {
      char inner[sizeof err->msg];
      snprintf(inner, sizeof inner, "%s", err->msg);
      wvbi_error_set(err, rc, "%s: aero: %s", path, inner);
    }
    snprintf(m->aero_file, sizeof m->aero_file, "%s", apath ? apath : "");
    m->has_aero = rc == 0;
    free(dir);
    free(apath);
    if (!rc && !(m->area > 0)) rc = wvbi_error_set(err, WVBI_EINPUT, "%s: reference_area_m2: required with aero", path);
  }
done:
  if (rc) locate(keys, path, err);
  wvbi_io_yaml_keys_free(keys);
  wvbi_vehicle_params_free(p);
  return rc;
}

int wvbi_vehicle_frequencies(const wvbi_vehicle_model *m, double *f, wvbi_error *err) {
  const size_t n = m->n_dof;
  if (n == 0) return WVBI_OK;
  double K[WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF], M[WVBI_VEHICLE_MAX_DOF * WVBI_VEHICLE_MAX_DOF];
  double w[WVBI_VEHICLE_MAX_DOF];
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      K[i + j * n] = m->K[i + j * n];
      M[i + j * n] = m->M[i + j * n];
    }
  lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', (lapack_int)n, K, (lapack_int)n, M, (lapack_int)n, w);
  if (info) return wvbi_error_set(err, WVBI_ENUMERIC, "vehicle %s: eigen-solution failed (%d)", m->name, (int)info);
  for (size_t i = 0; i < n; i++) f[i] = sqrt(fmax(w[i], 0.0)) / (2 * M_PI);
  return WVBI_OK;
}
