/* -*- c++ -*- ----------------------------------------------------------
   PDFRAC: command pd/graded, a graded node set of atom_style peri in the current box
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(pd/graded,PDGraded);
// clang-format on
#else

#ifndef LMP_PD_GRADED_H
#define LMP_PD_GRADED_H

#include "command.h"
#include "core/graded_lattice.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PDGraded : public Command {
 public:
  PDGraded(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

  // the fix property/atom that holds the per-node values, and their names
  static constexpr const char *storage_id() { return "PD_GRADED"; }

 private:
  struct Settings {
    int type = 0;
    double dx0 = 0.0, m = 0.0, rho = 0.0, thickness = 1.0;
    bool m_set = false, rho_set = false, thickness_set = false, body_set = false;
    pdfrac::GradedBox body;
    std::vector<pdfrac::GradedZone> zones;
  };

  void check_setup();
  void parse(int narg, char **arg, Settings &s);
  int parse_zone(int narg, char **arg, int iarg, Settings &s);
  int parse_body(int narg, char **arg, int iarg, Settings &s);
  double number(const char *arg, const std::string &what);
  double bound(const char *arg, const std::string &what, bool lower);
  void body_of_region(const char *id, Settings &s);
  void check_body(Settings &s);
  void find_storage(int index[3]);
  bigint create_nodes(const pdfrac::GradedLattice &lattice, const Settings &s);
  void finish(const pdfrac::GradedLattice &lattice, const Settings &s, bigint created);
};

}    // namespace LAMMPS_NS

#endif
#endif
