/* PDFRAC: the one place where LAMMPS API differences between versions are handled.
   LAMMPS_VERSION_NUMBER (yyyymmdd) is computed by the build from src/version.h. */
#ifndef PDFRAC_LAMMPS_COMPAT_H
#define PDFRAC_LAMMPS_COMPAT_H

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "fix.h"
#include "pair.h"

#include <cstring>
#include <string>
#include <vector>
#include "domain.h"
#include "modify.h"
#include "neighbor.h"

// keep a function out of its caller (own register allocation for a hot loop)
#if defined(__GNUC__)
#define PDFRAC_NOINLINE __attribute__((noinline))
#else
#define PDFRAC_NOINLINE
#endif

#if !defined(LAMMPS_VERSION_NUMBER)
#error "LAMMPS_VERSION_NUMBER must be defined by the build (see CMakeLists.txt)"
#endif

#include "neigh_request.h"

// peri/pmb's breaking rule. Up to LAMMPS 4 Feb 2025 a bond breaks when s > min(s0_i, s0_j),
// each node's s0 = max over its bonds of s00 - alpha s from the previous step; from LAMMPS
// 4 Jul 2026 (PERI fix of per-type-pair critical stretch) when s > s00_ij - alpha_ij
// max(smin_i, smin_j), with the node's smallest stretch smin stored in atom->smin. The two
// agree bit for bit when s00 and alpha are the same for all type pairs and alpha > 0. The
// build sets PDFRAC_PMB_PER_BOND_S0 from the tree (atom.h declares smin); the version
// decides for a build that does not.
#ifndef PDFRAC_PMB_PER_BOND_S0
#if LAMMPS_VERSION_NUMBER >= 20260704
#define PDFRAC_PMB_PER_BOND_S0 1
#else
#define PDFRAC_PMB_PER_BOND_S0 0
#endif
#endif

namespace pdfrac {
namespace compat {

  // the node's smallest bond stretch of the previous step (per-bond rule), or nullptr
  inline double *pmb_node_min_stretch(LAMMPS_NS::Atom *atom)
  {
#if PDFRAC_PMB_PER_BOND_S0
    return atom->smin;
#else
    (void) atom;
    return nullptr;
#endif
  }

  // a fix's occasional full neighbour list (the families are built from it once)
  template <class Style>
  inline void request_occasional_full_list(LAMMPS_NS::Neighbor *neighbor, Style *fix, int instance)
  {
#if LAMMPS_VERSION_NUMBER < 20220324
    // (request() may grow the requests array: index it afterwards)
    const int irequest = neighbor->request(fix, instance);
    auto *req = neighbor->requests[irequest];
    req->pair = 0;
    req->fix = 1;
    req->half = 0;
    req->full = 1;
    req->occasional = 1;
#else
    auto *req = neighbor->add_request(fix, LAMMPS_NS::NeighConst::REQ_FULL |
                                               LAMMPS_NS::NeighConst::REQ_OCCASIONAL);
    req->set_id(instance);
#endif
  }

// ghost communication of a style's own per-atom data
#if LAMMPS_VERSION_NUMBER < 20220324
  inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *f)
  {
    comm->forward_comm_fix(f);
  }
  inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *f)
  {
    comm->reverse_comm_fix(f);
  }
  inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *p)
  {
    comm->forward_comm_pair(p);
  }
  inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *p)
  {
    comm->reverse_comm_pair(p);
  }
  inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Compute *c)
  {
    comm->forward_comm_compute(c);
  }
  inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Compute *c)
  {
    comm->reverse_comm_compute(c);
  }
#else
  // the newer Comm overloads forward_comm/reverse_comm on Fix, Pair and Compute itself
  template <class Style> inline void forward_comm(LAMMPS_NS::Comm *comm, Style *style)
  {
    comm->forward_comm(style);
  }
  template <class Style> inline void reverse_comm(LAMMPS_NS::Comm *comm, Style *style)
  {
    comm->reverse_comm(style);
  }
#endif

  // all fixes of a given style (exact match)
  inline std::vector<LAMMPS_NS::Fix *> fixes_by_style(LAMMPS_NS::Modify *modify, const char *style)
  {
    std::vector<LAMMPS_NS::Fix *> found;
    for (int i = 0; i < modify->nfix; ++i)
      if (strcmp(modify->fix[i]->style, style) == 0) found.push_back(modify->fix[i]);
    return found;
  }

  // does a fix change the box's size or shape during a run, and so the shifts of the periodic
  // images? (Domain's own flag is also set by shrink-wrapped boundaries, which leave those
  // shifts alone, and by sub-domains that fix balance moves)
  inline bool fix_changes_box(LAMMPS_NS::Modify *modify)
  {
    for (int i = 0; i < modify->nfix; ++i)
      if (modify->fix[i]->box_change &
          (LAMMPS_NS::Fix::BOX_CHANGE_SIZE | LAMMPS_NS::Fix::BOX_CHANGE_SHAPE))
        return true;
    return false;
  }

  inline LAMMPS_NS::Fix *fix_by_id(LAMMPS_NS::Modify *modify, const char *id)
  {
#if LAMMPS_VERSION_NUMBER < 20211214
    int ifix = modify->find_fix(id);
    return ifix < 0 ? nullptr : modify->fix[ifix];
#else
    return modify->get_fix_by_id(id);
#endif
  }

  // a region by its ID, or nullptr (Domain keeps its regions in a set from mid 2022 on)
  inline LAMMPS_NS::Region *region_by_id(LAMMPS_NS::Domain *domain, const std::string &id)
  {
#if LAMMPS_VERSION_NUMBER < 20220623
    const int iregion = domain->find_region(id);
    return iregion < 0 ? nullptr : domain->regions[iregion];
#else
    return domain->get_region_by_id(id);
#endif
  }

  inline void minimum_image(LAMMPS_NS::Domain *domain, double &dx, double &dy, double &dz)
  {
#if LAMMPS_VERSION_NUMBER < 20250612
    domain->minimum_image(dx, dy, dz);
#else
    domain->minimum_image(FLERR, dx, dy, dz);
#endif
  }

}    // namespace compat
}    // namespace pdfrac

#endif
