#include "core/contact_law.h"

namespace pdfrac {

namespace {
  template <class L> ContactLaw make_contact_law()
  {
    ContactLaw law{L::name(),         L::ncoeffs,           {"", ""},
                   {"", ""},          L::from_micromodulus, L::uses_radius,
                   &L::force,         &L::energy,           &L::energy_continued,
                   &L::force_density, &L::energy_density};
    for (int k = 0; k < L::ncoeffs; k++) {
      law.coeff_name[k] = L::coeff_name(k);
      law.coeff_meaning[k] = L::coeff_meaning(k);
    }
    return law;
  }

  // restart files store a law's place here: new laws go at the end
  const ContactLaw kContactLaws[] = {
      make_contact_law<PmbContact>(), make_contact_law<LinearContact>(),
      make_contact_law<HertzContact>(), make_contact_law<QuadraticContact>()};
  constexpr int kNumContactLaws = (int) (sizeof(kContactLaws) / sizeof(kContactLaws[0]));
}    // namespace

const ContactLaw *find_contact_law(const std::string &name)
{
  for (const auto &law : kContactLaws)
    if (name == law.name) return &law;
  return nullptr;
}

std::vector<std::string> contact_law_names()
{
  std::vector<std::string> names;
  for (const auto &law : kContactLaws) names.emplace_back(law.name);
  return names;
}

int contact_law_index(const ContactLaw *law)
{
  for (int k = 0; k < kNumContactLaws; k++)
    if (law == &kContactLaws[k]) return k;
  return -1;
}

const ContactLaw *contact_law_at(int index)
{
  return index >= 0 && index < kNumContactLaws ? &kContactLaws[index] : nullptr;
}

bool contact_coeff_valid(const ContactLaw &law, int k, double value)
{
  return k >= 0 && k < law.ncoeffs && std::isfinite(value) && value > 0.0;
}

}    // namespace pdfrac
