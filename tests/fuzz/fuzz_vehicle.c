/* libFuzzer harness of the vehicle parameter files (docs/vehicles.md):
 * wvbi_vehicle_model_load on the input written as vehicles/v.yaml of a
 * scratch folder whose vehicle_aero/ holds the shipped coefficient tables (so
 * `aero: ../vehicle_aero/car.csv` resolves as in data/), then the model's
 * natural frequencies and wind loads. */
#include "fuzz_util.h"

#include "wvbi/vehicle.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  fz_init();
  fz_mkdir("vehicles");
  fz_mkdir("vehicle_aero");
  fz_copy("data/vehicle_aero/car.csv", "vehicle_aero/car.csv");
  fz_copy("data/vehicle_aero/high-sided-lorry.csv", "vehicle_aero/high-sided-lorry.csv");
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_write("vehicles/v.yaml", data, size);
  wvbi_vehicle_model m;
  wvbi_error err = {0};
  int rc = wvbi_vehicle_model_load(fz_path("vehicles/v.yaml"), &m, &err);
  fz_check_error(rc, &err);
  if (rc) return 0;
  /* Used as a run uses it; the values themselves are range-checked by the
   * loader, not here (absurd but finite physics is not a parser's finding). */
  double f[WVBI_VEHICLE_MAX_DOF], out[WVBI_VEHICLE_MAX_DOF] = {0};
  (void)wvbi_vehicle_frequencies(&m, f, &err);
  for (double u = -30; u <= 30; u += 7.5) (void)wvbi_vehicle_wind_load(&m, 1.25, u, 2.0, 25.0, 1, out);
  return 0;
}
