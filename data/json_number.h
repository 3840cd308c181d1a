// Numbers in JSON output. JSON has no NaN or infinity: the result files (fit_io.h) write every
// non-finite number as null; the fit state (fit_state.h), which must read back exactly what it
// wrote, uses the same null for NaN and its own spelling for the infinities.
#ifndef CAPFIT_DATA_JSON_NUMBER_H_
#define CAPFIT_DATA_JSON_NUMBER_H_

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>

namespace capfit {

inline nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// A matrix as an array of rows, each entry written by `number`.
inline nlohmann::json JsonMatrix(const Eigen::MatrixXd& m,
                                 nlohmann::json (*number)(double) = JsonNumber) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(number(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace capfit

#endif  // CAPFIT_DATA_JSON_NUMBER_H_
