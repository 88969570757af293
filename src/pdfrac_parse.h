/* PDFRAC: numbers from input commands. utils::numeric turns "1e400" into infinity, which
   passes every "> 0" check; a PDFRAC command takes finite numbers only. */
#ifndef PDFRAC_PARSE_H
#define PDFRAC_PARSE_H

#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace pdfrac {

// the number in str, or an ERROR "<command>: <what> must be a finite number, got <str>"
inline double finite_numeric(const char *file, int line, const std::string &str,
                             LAMMPS_NS::LAMMPS *lmp, const std::string &command,
                             const std::string &what)
{
  // LAMMPS from 2023 rejects "1e400" and "inf" itself, but without naming the argument
  char *end = nullptr;
  const double raw = strtod(str.c_str(), &end);
  if (end != str.c_str() && *end == '\0' && !std::isfinite(raw))
    lmp->error->all(file, line, "{}: {} must be a finite number, got {}", command, what, str);
  const double value = LAMMPS_NS::utils::numeric(file, line, str.c_str(), false, lmp);
  if (!std::isfinite(value))
    lmp->error->all(file, line, "{}: {} must be a finite number, got {}", command, what, str);
  return value;
}

}    // namespace pdfrac

#endif
