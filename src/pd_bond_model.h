/* PDFRAC: what the bond-family fix needs from a PD pair style to build families.
   A pair style that owns bonds implements this; the fix holds no physics. */
#ifndef PDFRAC_PD_BOND_MODEL_H
#define PDFRAC_PD_BOND_MODEL_H

namespace PDFRAC_NS {

class PDBondModel {
 public:
  virtual ~PDBondModel() = default;

  // largest reference bond length of any family (for the box-size check)
  virtual double max_bond_length() const = 0;

  // is the pair (itype, jtype) with reference bond vector xi (length r0) a bond, and with
  // what weight (partial-volume fraction times kernel shape)? vi, vj: node volumes
  virtual bool make_bond(int itype, int jtype, const double *xi, double r0, double vi, double vj,
                         double &weight) const = 0;

  // micromodulus scale of a bond between the types (the kernel shape is in the weight)
  virtual double bond_stiffness(int itype, int jtype) const = 0;
  // continuum integral of c(xi) |xi| over a full horizon of a node of this type
  virtual double bulk_stiffness(int itype) const = 0;
  // scale bonds near free surfaces to the bulk stiffness when the families are built
  virtual bool surface_correction() const = 0;

  // Silling-Askari stable time step of the families (intact bonds only, or all)
  virtual double stable_timestep(bool intact_only) = 0;

  // how bond geometries are stored: a shared table when they fit (AUTO), always per bond,
  // or a table or an error
  enum Storage { STORAGE_AUTO = 0, STORAGE_TABLE = 1, STORAGE_BOND = 2 };
  virtual int geometry_storage() const { return STORAGE_AUTO; }

  // keep atom_style peri's x0 as LAMMPS set it (creation or data file), as peri/pmb does,
  // instead of taking the positions at the family build as the reference
  virtual bool keeps_atom_x0() const { return false; }
};

}    // namespace PDFRAC_NS

#endif
