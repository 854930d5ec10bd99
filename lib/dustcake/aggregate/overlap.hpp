#pragma once
// Exact volumes of a sphere inside simple regions, so that grains partly inside a measuring region count with
// the part that is inside (filling factor of an inner cylinder or a slab). SI units.
namespace dustcake::aggregate {

/// Volume of a sphere (radius r, centre height zc) between the planes z_lo < z_hi [m^3]. Closed form from
/// the spherical cap V_cap(h) = pi h^2 (3 r - h) / 3.
double sphere_slab_volume(double r, double zc, double z_lo, double z_hi);

/// Area of the intersection of two discs of radii a and b whose centres are a distance d apart [m^2].
double disc_disc_area(double a, double b, double d);

/// Volume of a sphere (radius r, centre at axial distance d from the axis of a cylinder of radius R, centre
/// height zc) inside the cylinder and between z_lo < z_hi [m^3]. Integral over z of the exact disc-disc
/// area (slice of radius sqrt(r^2 - z^2) against the cylinder's disc), by GSL adaptive Gauss-Kronrod (QAGP)
/// with the kinks of the integrand (where the slice touches the cylinder wall from inside or outside) as
/// break points; relative error below 1e-10. Fully inside / outside spheres short-cut to 4/3 pi r^3 / 0.
double sphere_cylinder_volume(double r, double d, double zc, double R, double z_lo, double z_hi);

}  // namespace dustcake::aggregate
