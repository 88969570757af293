/* PDFRAC: a contact law and its coefficients from input arguments, "<law> c1 ...", for
   pair_style pd/bond's contact keyword and fix pd/projectile's penalty shell
   (core/contact_law.h). Every misuse is an ERROR naming the command, the argument and
   what is expected. */
#ifndef PDFRAC_CONTACT_H
#define PDFRAC_CONTACT_H

#include "core/contact_law.h"
#include "pdfrac_parse.h"

#include <cstdlib>
#include <string>
#include <vector>

namespace pdfrac {

// the laws a command takes, "a, b or c" (without the micromodulus laws unless pair_laws)
inline std::string contact_law_list(bool pair_laws)
{
  std::vector<std::string> names;
  for (const auto &n : contact_law_names())
    if (pair_laws || !find_contact_law(n)->from_micromodulus) names.push_back(n);
  std::string list;
  for (size_t k = 0; k < names.size(); k++)
    list += (k == 0 ? "" : (k + 1 == names.size() ? " or " : ", ")) + names[k];
  return list;
}

// the coefficients of a law for messages: "E* (effective modulus, pressure)"
inline std::string contact_coeff_list(const ContactLaw &law)
{
  std::string list;
  for (int k = 0; k < law.ncoeffs; k++)
    list += std::string(k ? ", " : "") + law.coeff_name[k] + " (" + law.coeff_meaning[k] + ")";
  return list;
}

// the law at arg[iarg] with its coefficients after it, of `command`'s keyword `keyword`
// (for messages, e.g. "contact"); pair_laws: the laws from a micromodulus are allowed.
// Returns the number of arguments used, 1 + the law's coefficients
inline int parse_contact_law(const char *file, int line, LAMMPS_NS::LAMMPS *lmp,
                             const std::string &command, const std::string &keyword, int iarg,
                             int narg, char **arg, bool pair_laws, ContactChoice &choice)
{
  const std::string name = arg[iarg];
  const ContactLaw *law = find_contact_law(name);
  if (!law)
    lmp->error->all(file, line, "{}: unknown {} law '{}', expected {}", command, keyword, name,
                    contact_law_list(pair_laws));
  if (law->from_micromodulus && !pair_laws)
    lmp->error->all(file, line,
                    "{}: {} law '{}' takes its stiffness from pair_style pd/bond's "
                    "micromodulus, expected {}",
                    command, keyword, name, contact_law_list(false));
  if (iarg + 1 + law->ncoeffs > narg)
    lmp->error->all(file, line, "{}: {} law '{}' needs {} coefficient{}: {}", command, keyword,
                    name, law->ncoeffs, law->ncoeffs == 1 ? "" : "s", contact_coeff_list(*law));
  choice.law = law;
  for (int k = 0; k < kMaxContactCoeffs; k++) choice.coeff[k] = 0.0;
  for (int k = 0; k < law->ncoeffs; k++) {
    const std::string what = keyword + " " + name + " " + law->coeff_name[k];
    const char *str = arg[iarg + 1 + k];
    char *end = nullptr;
    strtod(str, &end);
    if (end == str || *end != '\0')
      lmp->error->all(file, line, "{}: {} ({}) must be a number, got {}", command, what,
                      law->coeff_meaning[k], str);
    const double value = finite_numeric(file, line, str, lmp, command, what);
    if (!contact_coeff_valid(*law, k, value))
      lmp->error->all(file, line, "{}: {} ({}) must be > 0, got {}", command, what,
                      law->coeff_meaning[k], str);
    choice.coeff[k] = value;
  }
  return 1 + law->ncoeffs;
}

}    // namespace pdfrac

#endif
