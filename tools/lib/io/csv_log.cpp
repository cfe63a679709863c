#include "tools/lib/io/csv_log.hpp"

#include <cerrno>
#include <cstring>

#include "tools/lib/io/output_file.hpp"

namespace windhover::tools {

const char* CsvLog::header() {
  return "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,p_radps,q_radps,r_radps,"
         "ref_x_m,ref_y_m,ref_z_m,rx_mps2,ry_mps2,rz_mps2,roll_ref_rad,pitch_ref_rad,"
         "u1,u2,u3,u4,omega1_radps,omega2_radps,omega3_radps,omega4_radps,"
         "esc1,esc2,esc3,esc4,mass_true_kg,mass_est_kg,dist_x_true_mps2,dist_x_est_mps2,"
         "dist_y_true_mps2,dist_y_est_mps2,dist_z_true_mps2";
}

CsvLog::CsvLog(const std::string& path)
    : path_(path), partial_(partial_name(path)), f_(std::fopen(partial_.c_str(), "w")) {
  if (f_ == nullptr) {
    errno_ = errno;
    error_ = path_ + ": " + std::strerror(errno_);
  } else if (std::fprintf(f_, "%s\n", header()) < 0) {
    failed_ = true;
    errno_ = errno;
  }
}

CsvLog::~CsvLog() {
  if (f_ != nullptr) {
    std::fclose(f_);
    discard_file(partial_, path_);
  }
}

void CsvLog::on_tick(const TickRecord& r) {
  if (!ok()) return;
  const sitl::State& x = r.state;
  int n = std::fprintf(f_, "%.2f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
                       r.t_s, x.pos_m[0], x.pos_m[1], x.pos_m[2], x.vel_mps[0], x.vel_mps[1],
                       x.vel_mps[2], x.att_rad[0], x.att_rad[1], x.att_rad[2], x.rate_radps[0],
                       x.rate_radps[1], x.rate_radps[2], r.reference_m[0], r.reference_m[1],
                       r.reference_m[2]);
  if (n >= 0 && r.fc != nullptr) {
    const app::FlightTelemetry& t = *r.fc;
    n = std::fprintf(f_, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d,%.9g",
                     t.accel_cmd_mps2[0], t.accel_cmd_mps2[1], t.accel_cmd_mps2[2], t.roll_ref_rad,
                     t.pitch_ref_rad, t.u[0], t.u[1], t.u[2], t.u[3], t.omega_radps[0],
                     t.omega_radps[1], t.omega_radps[2], t.omega_radps[3], t.esc_cmd[0], t.esc_cmd[1],
                     t.esc_cmd[2], t.esc_cmd[3], r.truth.mass_kg);
    if (n >= 0) {
      n = std::fprintf(f_, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t.estimates.mass_kg,
                       r.truth.dist_mps2[0], t.estimates.dist_x_mps2, r.truth.dist_mps2[1],
                       t.estimates.dist_y_mps2, r.truth.dist_mps2[2]);
    }
  } else if (n >= 0) {
    // Last sample: no control step ran; controller columns stay empty.
    n = std::fprintf(f_, ",,,,,,,,,,,,,,,,,,%.9g,,%.9g,,%.9g,,%.9g\n", r.truth.mass_kg,
                     r.truth.dist_mps2[0], r.truth.dist_mps2[1], r.truth.dist_mps2[2]);
  }
  if (n < 0 && !failed_) {
    failed_ = true;
    errno_ = errno;
  }
}

bool CsvLog::close() {
  if (f_ == nullptr) return false;
  errno = 0;
  if (std::fflush(f_) != 0 && !failed_) {
    failed_ = true;
    errno_ = errno;
  }
  if (std::fclose(f_) != 0 && !failed_) {
    failed_ = true;
    errno_ = errno;
  }
  f_ = nullptr;
  if (failed_) {
    discard_file(partial_, path_);
    error_ = path_ + ": " + std::strerror(errno_ != 0 ? errno_ : EIO);
    return false;
  }
  return publish_file(partial_, path_, error_);
}

}  // namespace windhover::tools
