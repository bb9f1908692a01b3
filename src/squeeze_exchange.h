/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: ghost exchanges of per-atom arrays (width doubles per atom) through LAMMPS's
   communication, for the pair style (the partner counts of vreg auto) and the stable mode's fix
   (its solver's vectors). The owner's pack/unpack functions hand over to this class.
   SPDX-License-Identifier: GPL-2.0-or-later

   forward: every ghost gets its owner's values; reverse: every ghost's values are added to its
   owner's. restrict_to(flags): from there only atoms whose flag is > 0 travel (both sides of an
   exchange hold the same flags, a ghost's is its owner's, so the k-th value one side packs is the
   k-th the other unpacks; the message is shorter than the receive's bound, which MPI allows).
   On one rank every ghost is a periodic image of an owned atom (image_owners): the stable mode's
   solve then takes that atom's unknowns for the ghost's and exchanges nothing.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_EXCHANGE_H
#define SQUEEZE_EXCHANGE_H

#include "atom.h"
#include "comm.h"
#include "neighbor.h"
#include "squeeze_compat.h"

#include <algorithm>
#include <vector>

namespace squeeze_exchange {

using LAMMPS_NS::bigint;

class GhostExchange {
 public:
  // data of nlocal + nghost atoms, width values each; Owner: the Pair or Fix whose pack/unpack
  // functions call this class's
  template <class Owner>
  void exchange(LAMMPS_NS::LAMMPS *lmp, Owner *owner, double *array, int w, bool forward)
  {
    data = array;
    width = w;
    if (forward)
      squeeze_compat::forward_comm(lmp->comm, owner);
    else
      squeeze_compat::reverse_comm(lmp->comm, owner);
    data = nullptr;
  }

  // One rank: the owned atom of every ghost (each a periodic image), indexed by the ghost's
  // local index minus nlocal; found by one exchange per neighbour-list build
  template <class Owner> const std::vector<int> &image_owners(LAMMPS_NS::LAMMPS *lmp, Owner *owner)
  {
    const int nlocal = lmp->atom->nlocal, nghost = lmp->atom->nghost;
    if (image_build != lmp->neighbor->ncalls || static_cast<int>(image_owner.size()) != nghost) {
      // each atom's own index, sent through the swaps unrestricted: an image of an image
      // receives the index its source received
      std::vector<double> index(nlocal + nghost);
      for (int i = 0; i < nlocal; i++) index[i] = i;
      const double *const flags = mask;
      mask = nullptr;
      exchange(lmp, owner, index.data(), 1, true);
      mask = flags;
      image_owner.resize(nghost);
      for (int g = 0; g < nghost; g++) image_owner[g] = static_cast<int>(index[nlocal + g]);
      image_build = lmp->neighbor->ncalls;
    }
    return image_owner;
  }

  // from here exchange only the atoms whose flag is > 0 (nullptr: all); each swap's flagged
  // atoms are listed at its first use and reused until the flags change
  void restrict_to(const double *atom_flags)
  {
    mask = atom_flags;
    subsets.clear();
  }

  // The solve exchanges one array per CG iteration twice, most often 3 wide: that width
  // unrolled, and the contiguous sides as block copies; restricted, the flagged atoms of the swap.
  int pack_forward(int n, const int *list, double *buf)
  {
    const int w = width;
    if (mask) {
      int m = 0;
      for (const int a : subset(list, -1, n))
        for (int c = 0; c < w; c++) buf[m++] = data[w * static_cast<bigint>(a) + c];
      return m;
    }
    if (w == 3) {
      for (int k = 0; k < n; k++) {
        const double *const a = data + 3 * static_cast<bigint>(list[k]);
        buf[3 * k] = a[0];
        buf[3 * k + 1] = a[1];
        buf[3 * k + 2] = a[2];
      }
    } else {
      for (int k = 0; k < n; k++)
        for (int c = 0; c < w; c++) buf[w * k + c] = data[w * static_cast<bigint>(list[k]) + c];
    }
    return w * n;
  }

  void unpack_forward(int n, int first, const double *buf)
  {
    const int w = width;
    if (mask) {
      int m = 0;
      for (const int a : subset(nullptr, first, n))
        for (int c = 0; c < w; c++) data[w * static_cast<bigint>(a) + c] = buf[m++];
      return;
    }
    std::copy(buf, buf + w * n, data + w * static_cast<bigint>(first));
  }

  int pack_reverse(int n, int first, double *buf)
  {
    const int w = width;
    if (mask) {
      int m = 0;
      for (const int a : subset(nullptr, first, n))
        for (int c = 0; c < w; c++) buf[m++] = data[w * static_cast<bigint>(a) + c];
      return m;
    }
    const double *const from = data + w * static_cast<bigint>(first);
    std::copy(from, from + w * n, buf);
    return w * n;
  }

  void unpack_reverse(int n, const int *list, const double *buf)
  {
    const int w = width;
    if (mask) {
      int m = 0;
      for (const int a : subset(list, -1, n))
        for (int c = 0; c < w; c++) data[w * static_cast<bigint>(a) + c] += buf[m++];
      return;
    }
    if (w == 3) {
      for (int k = 0; k < n; k++) {
        double *const a = data + 3 * static_cast<bigint>(list[k]);
        a[0] += buf[3 * k];
        a[1] += buf[3 * k + 1];
        a[2] += buf[3 * k + 2];
      }
    } else {
      for (int k = 0; k < n; k++)
        for (int c = 0; c < w; c++) data[w * static_cast<bigint>(list[k]) + c] += buf[w * k + c];
    }
  }

 private:
  double *data = nullptr;    // the array of the exchange in progress
  int width = 0;
  const double *mask = nullptr;
  struct Subset {
    const int *list;    // the swap's send list (pack forward, unpack reverse), or nullptr and
    int first, n;       // its ghosts first .. first + n (unpack forward, pack reverse)
    std::vector<int> atoms;
  };
  std::vector<Subset> subsets;
  // image_owners(): image_owner[g - nlocal] is ghost g's atom
  std::vector<int> image_owner;
  bigint image_build = -1;    // neighbor->ncalls when image_owner was found

  const std::vector<int> &subset(const int *list, int first, int n)
  {
    for (const auto &s : subsets)
      if (s.list == list && s.first == first && s.n == n) return s.atoms;
    subsets.push_back({list, first, n, {}});
    std::vector<int> &atoms = subsets.back().atoms;
    for (int k = 0; k < n; k++) {
      const int a = list ? list[k] : first + k;
      if (mask[a] > 0.0) atoms.push_back(a);
    }
    return atoms;
  }
};

}    // namespace squeeze_exchange

#endif
