/* PDFRAC as a LAMMPS plugin, the loader's half (pdfracplugin.so, the file users load).

   A plugin holds C++ classes compiled against one LAMMPS version's headers. Loaded into
   another version, it either fails to open (LAMMPS only logs "Open of file ... failed" and
   the deck stops later on an unknown style) or opens and runs with another class layout.
   This loader has no link-time reference to LAMMPS, so it always opens. It asks the host
   for its version through the library interface (lammps_version(), the same since 2020),
   compares it with its own and ends the deck with an ERROR naming both, through the host's
   own Error::all (looked up by name: LAMMPS 2021 has all(file, line, text), later versions
   all(file, line, failed, text)). Otherwise it loads pdfrac_styles.so from its own folder,
   which registers the styles. It relies on class LAMMPS starting with its memory and error
   pointers, as it does in every version since 2021. */

#include "lammps.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#ifndef LAMMPS_VERSION_NUMBER
#error "LAMMPS_VERSION_NUMBER must be defined by the build (see CMakeLists.txt)"
#endif
// the version this plugin reports as its own: the tree's, or another one to test the check
#ifndef PDFRAC_PLUGIN_CLAIMED_VERSION
#define PDFRAC_PLUGIN_CLAIMED_VERSION LAMMPS_VERSION_NUMBER
#endif

namespace {
std::string version_name(int number)
{
  static const char *const months[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                       "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  const int year = number / 10000, month = (number / 100) % 100, day = number % 100;
  if (month < 1 || month > 12) return std::to_string(number);
  return std::to_string(day) + " " + months[month - 1] + " " + std::to_string(year);
}

std::string own_folder()
{
  Dl_info info;
  if (dladdr(reinterpret_cast<void *>(&own_folder), &info) == 0 || !info.dli_fname) return ".";
  const std::string path = info.dli_fname;
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// Error::all of the host, by its mangled name (Itanium C++ ABI: `this` first)
const char kErrorAll4[] =
    "_ZN9LAMMPS_NS5Error3allERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEiiS8_";
const char kErrorAll3[] =
    "_ZN9LAMMPS_NS5Error3allERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEiS8_";
using ErrorAll4 = void (*)(void *, const std::string &, int, int, const std::string &);
using ErrorAll3 = void (*)(void *, const std::string &, int, const std::string &);
constexpr int kNoPointer = -2;    // Error::NOPOINTER: no argument to point at

// an error of all ranks (every rank loads the plugin), as a LAMMPS ERROR
[[noreturn]] void fail(void *lmp, const std::string &message)
{
  void *error = static_cast<LAMMPS_NS::LAMMPS *>(lmp)->error;
  if (auto all4 = reinterpret_cast<ErrorAll4>(dlsym(RTLD_DEFAULT, kErrorAll4)))
    all4(error, __FILE__, __LINE__, kNoPointer, message);
  else if (auto all3 = reinterpret_cast<ErrorAll3>(dlsym(RTLD_DEFAULT, kErrorAll3)))
    all3(error, __FILE__, __LINE__, message);
  // a host without either: say it and stop
  fprintf(stderr, "ERROR: %s\n", message.c_str());
  fflush(stderr);
  abort();
}

int host_version(void *lmp)
{
  using Version = int (*)(void *);
  auto version = reinterpret_cast<Version>(dlsym(RTLD_DEFAULT, "lammps_version"));
  return version ? version(lmp) : 0;
}
}    // namespace

extern "C" __attribute__((visibility("default"))) void lammpsplugin_init(void *lmp, void *handle,
                                                                         void *regfunc)
{
  const int host = host_version(lmp), own = PDFRAC_PLUGIN_CLAIMED_VERSION;
  if (host != own)
    fail(lmp, "plugin load: pdfracplugin.so was built for LAMMPS " + version_name(own) + " (" +
                  std::to_string(own) + ") and cannot run in this LAMMPS " + version_name(host) +
                  " (" + std::to_string(host) +
                  "): build PDFRAC against this LAMMPS's source tree (tools/build.sh "
                  "-DLAMMPS_SOURCE_DIR=<tree>) and load that build's src/plugin/pdfracplugin.so");

  const std::string styles = own_folder() + "/pdfrac_styles.so";
  dlerror();
  void *dso = dlopen(styles.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!dso) {
    const char *why = dlerror();
    fail(lmp, "plugin load: pdfracplugin.so cannot open its styles " + styles + ": " +
                  (why ? why : "unknown reason") +
                  " (is the host LAMMPS built with the PERI and PLUGIN packages?)");
  }
  using RegisterStyles = void (*)(void *, void *, void *);
  auto reg = reinterpret_cast<RegisterStyles>(dlsym(dso, "pdfrac_register_styles"));
  if (!reg) fail(lmp, "plugin load: " + styles + " has no pdfrac_register_styles");
  reg(lmp, handle, regfunc);
}
