// The workgroup sum of the fast Lambert level's moments (pem_level0_moments.comp,
// pem_moments_total.comp): per channel c, vec4(sum L_c omega q, sum L_c omega).
// Each invocation sums a few terms in float, then a shared-memory tree adds them.
shared vec4 pem_moment_partial[3][64];

// Call from all 64 invocations; invocation 0 gets the group's totals in s.
void pem_reduce_moments(inout vec4 s[3]) {
  uint i = gl_LocalInvocationID.x;
  for (int c = 0; c < 3; ++c) pem_moment_partial[c][i] = s[c];
  barrier();
  for (uint stride = 32u; stride > 0u; stride >>= 1u) {
    if (i < stride)
      for (int c = 0; c < 3; ++c) pem_moment_partial[c][i] += pem_moment_partial[c][i + stride];
    barrier();
  }
  for (int c = 0; c < 3; ++c) s[c] = pem_moment_partial[c][0];
}
