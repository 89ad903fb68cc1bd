#pragma once
// Large arrays on transparent huge pages.
//
// A fresh page of memory costs a fault when it is first written, and on the
// virtual machines we measure on a fault costs about 5 microseconds: a
// million-vertex head writes some 500 MB of fresh arrays, which was a third
// of its detection. Asked for before the first write, huge pages (2 MB) make
// those faults 512 times fewer. Arrays under 4 MB (every mesh below ~150k
// vertices) are left alone, and where the kernel has no transparent huge
// pages the advice is a no-op.
#include <cstddef>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// Advises the kernel to back [data, data + bytes) with huge pages; call it
// before the memory is first written. Does nothing below 4 MB or off Linux.
void advise_huge_pages(void* data, size_t bytes);

// v = n copies of value, its storage advised first.
template <class T>
void assign_on_huge_pages(std::vector<T>& v, size_t n, const T& value) {
  if (v.capacity() < n) {
    std::vector<T>().swap(v);
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
  }
  v.assign(n, value);
}

// A rows x cols matrix of zeros, its storage advised first.
template <class Matrix>
Matrix zeros_on_huge_pages(Eigen::Index rows, Eigen::Index cols) {
  Matrix m(rows, cols);
  advise_huge_pages(m.data(), sizeof(typename Matrix::Scalar) * static_cast<size_t>(m.size()));
  m.setZero();
  return m;
}

}  // namespace facerig
