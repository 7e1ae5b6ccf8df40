// Shared by the PEM build kernels (renderer/pem/pem_build.cpp).
#include "pem_params.glsl"

uint pem_wrap(int x, uint width) {
  int w = int(width);
  return uint(((x % w) + w) % w);
}

// Index (in floats) of texel (x, y) of a sparse footprint, or -1 outside it. Level widths
// are powers of two, so wrapping is a mask: integer division is slow on CPU devices, and the
// filters call this for every tap.
int pem_sparse_index(uint offset, uint x0, uint y0, uint w, uint h, uint width, int x, uint y) {
  if (y < y0 || y >= y0 + h) return -1;
  uint dx = uint(x - int(x0)) & (width - 1u);
  if (dx >= w) return -1;
  return int(offset + ((y - y0) * w + dx) * 3u);
}
