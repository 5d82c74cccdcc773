# Shape pipeline library (spherical harmonics, meshes, mass properties, sphere filling,
# template library). Filled by the shape-pipeline work.
