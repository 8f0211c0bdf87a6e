// The only C++ in wvbi: a thin extern "C" layer over SUMO's libsumo, or
// libtraci when compiled with WVBI_TRACI (same API, TraCI connection).
#ifdef WVBI_TRACI
#include <libsumo/libtraci.h>
namespace ns = libtraci;
#define API_NAME wvbi_traffic_shim_libtraci
#define BACKEND "libtraci"
#else
#include <libsumo/libsumo.h>
namespace ns = libsumo;
#define API_NAME wvbi_traffic_shim_libsumo
#define BACKEND "libsumo"
#endif

#include <locale.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <unordered_map>
#include <vector>

#include "sumo_shim.h"
extern "C" {
#include "wvbi/core.h"
}

namespace {

// SUMO's message, with a long path in it shortened, never its reason (wvbi_core_format_message)
void put(char *err, size_t n, const char *what, const std::exception &e) {
  if (err && n) wvbi_core_format_message(err, n, "%s: %s: %s", BACKEND, what, e.what());
}

// SUMO reads the numbers of its files with strtod in the thread's locale: a host in a decimal-comma
// locale got "Invalid Number Format (double) 0.1". Every call that reaches SUMO runs in the C locale,
// for its thread only (docs/design.md, "Numbers in the C locale").
locale_t c_locale() {
  static const locale_t c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
  return c;
}
struct in_c_locale {
  const locale_t old = c_locale() ? uselocale(c_locale()) : (locale_t)0;
  in_c_locale() = default;
  in_c_locale(const in_c_locale &) = delete;
  in_c_locale &operator=(const in_c_locale &) = delete;
  ~in_c_locale() {
    if (c_locale()) uselocale(old);
  }
};

void put_other(char *err, size_t n, const char *what) {
  if (err && n) std::snprintf(err, n, "%s: %s: an exception that is no std::exception", BACKEND, what);
}

// s into dst of n bytes, cut at n - 1 (as snprintf's "%s", without its parser); the option values only
void copy(char *dst, size_t n, const std::string &s) {
  if (!n) return;
  const size_t k = s.size() < n - 1 ? s.size() : n - 1;
  std::memcpy(dst, s.data(), k);
  dst[k] = '\0';
}

// What does not change during a vehicle's trip: its type, class and length, asked of SUMO on its first
// step only (each query is a search of SUMO's vehicles by name). Its id, type and class are handed out
// as pointers into the map (ids of any length, no copy per step): the nodes of an unordered_map stay
// where they are when it grows, and it is cleared only when a simulation starts or closes.
struct fixed {
  std::string type, vclass;
  double length;
};
std::unordered_map<std::string, fixed> fixed_of;

int start(const char *const *argv, int argc, int port, char *err, size_t n) {
  const in_c_locale c;
  try {
    fixed_of.clear();
    std::vector<std::string> cmd(argv, argv + argc);
#ifdef WVBI_TRACI
    ns::Simulation::init(port, 60, "localhost");
    (void)cmd;
#else
    (void)port;
    ns::Simulation::start(cmd);
#endif
    return 0;
  } catch (const std::exception &e) {
    put(err, n, "cannot start", e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, "cannot start");
    return -1;
  }
}

int step_to(double t, char *err, size_t n) {
  const in_c_locale c;
  try {
    ns::Simulation::step(t);
    return 0;
  } catch (const std::exception &e) {
    put(err, n, "step", e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, "step");
    return -1;
  }
}

double sim_time() { return ns::Simulation::getTime(); }
double delta() { return ns::Simulation::getDeltaT(); }

void vehicle_pose(const std::string &id, double xyz[3], double *angle) {
  const libsumo::TraCIPosition p = ns::Vehicle::getPosition3D(id);
  xyz[0] = p.x;
  xyz[1] = p.y;
  xyz[2] = p.z;
  *angle = ns::Vehicle::getAngle(id);
}

int pose(const char *id, double xyz[3], double *angle, char *err, size_t n) {
  const in_c_locale c;
  try {
    vehicle_pose(id, xyz, angle);
    return 0;
  } catch (const std::exception &e) {
    put(err, n, id, e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, id);
    return -1;
  }
}

int edge_vehicles(const char *edge, wvbi_sumo_state *out, int cap, char *err, size_t n) {
  const in_c_locale c;
  try {
    const std::vector<std::string> ids = ns::Edge::getLastStepVehicleIDs(edge);
    int k = 0;
    for (const std::string &id : ids) {
      if (k == cap) break;
      wvbi_sumo_state &s = out[k++];
      auto f = fixed_of.find(id);
      if (f == fixed_of.end())
        f = fixed_of
                .emplace(
                    id, fixed{ns::Vehicle::getTypeID(id), ns::Vehicle::getVehicleClass(id), ns::Vehicle::getLength(id)})
                .first;
      s.id = f->first.c_str();
      s.type = f->second.type.c_str();
      s.vclass = f->second.vclass.c_str();
      s.length = f->second.length;
      s.lane = ns::Vehicle::getLaneIndex(id);
      s.speed = ns::Vehicle::getSpeed(id);
      s.lat = ns::Vehicle::getLateralLanePosition(id);
      vehicle_pose(id, s.xyz, &s.angle);
    }
    return k;
  } catch (const std::exception &e) {
    put(err, n, edge, e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, edge);
    return -1;
  }
}

int set_edge_speed(const char *edge, double v, char *err, size_t n) {
  const in_c_locale c;
  try {
    ns::Edge::setMaxSpeed(edge, v);
    return 0;
  } catch (const std::exception &e) {
    put(err, n, edge, e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, edge);
    return -1;
  }
}

int lanes(wvbi_sumo_lane_fn fn, void *ctx, char *err, size_t n) {
  const in_c_locale c;
  double *xyz = nullptr; // malloc'd: no template of ours to export
  size_t cap = 0;
  try {
    for (const std::string &id : ns::Lane::getIDList()) {
      const libsumo::TraCIPositionVector shape = ns::Lane::getShape(id);
      const size_t np = shape.value.size();
      if (3 * np > cap) {
        cap = 3 * np + 64;
        double *nx = static_cast<double *>(std::realloc(xyz, cap * sizeof *xyz));
        if (!nx) {
          std::free(xyz);
          if (err && n) std::snprintf(err, n, "%s: lanes: out of memory", BACKEND);
          return -1;
        }
        xyz = nx;
      }
      for (size_t k = 0; k < np; k++) {
        const libsumo::TraCIPosition &p = shape.value[k];
        xyz[3 * k] = p.x;
        xyz[3 * k + 1] = p.y;
        xyz[3 * k + 2] = p.z == libsumo::INVALID_DOUBLE_VALUE ? 0.0 : p.z;
      }
      std::string next;
      for (const libsumo::TraCIConnection &c : ns::Lane::getLinks(id)) {
        if (!next.empty()) next += ' ';
        next += ns::Lane::getEdgeID(c.approachedLane);
      }
      fn(ctx, id.c_str(), ns::Lane::getEdgeID(id).c_str(), ns::Lane::getWidth(id), ns::Lane::getLength(id), xyz,
         (int)np, next.c_str());
    }
    std::free(xyz);
    return 0;
  } catch (const std::exception &e) {
    std::free(xyz);
    put(err, n, "lanes", e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    std::free(xyz);
    put_other(err, n, "lanes");
    return -1;
  }
}

int option(const char *name, char *out, size_t n_out, char *err, size_t n) {
  const in_c_locale c;
  try {
    copy(out, n_out, ns::Simulation::getOption(name));
    return 0;
  } catch (const std::exception &e) {
    put(err, n, name, e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, name);
    return -1;
  }
}

int vtypes(void (*fn)(void *ctx, const char *id), void *ctx, char *err, size_t n) {
  const in_c_locale c;
  try {
    for (const std::string &id : ns::VehicleType::getIDList()) fn(ctx, id.c_str());
    return 0;
  } catch (const std::exception &e) {
    put(err, n, "vehicle types", e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, "vehicle types");
    return -1;
  }
}

int remove_vehicle(const char *id, char *err, size_t n) {
  const in_c_locale c;
  try {
    ns::Vehicle::remove(id);
    return 0;
  } catch (const std::exception &e) {
    put(err, n, id, e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, id);
    return -1;
  }
}

int version(char *out, size_t n_out, char *err, size_t n) {
  const in_c_locale c;
  try {
    copy(out, n_out, ns::Simulation::getVersion().second);
    return 0;
  } catch (const std::exception &e) {
    put(err, n, "version", e);
    return -1;
  } catch (...) { // not a std::exception: said, not let through the C frames
    put_other(err, n, "version");
    return -1;
  }
}

void close_sim() {
  const in_c_locale c;
  fixed_of.clear();
  try {
    ns::Simulation::close();
  } catch (...) {}
}

} // namespace

extern "C" const wvbi_sumo_api API_NAME = {BACKEND,       start,          step_to,   sim_time, delta,
                                           edge_vehicles, set_edge_speed, pose,      lanes,    option,
                                           vtypes,        remove_vehicle, close_sim, version};
