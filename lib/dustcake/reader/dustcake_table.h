/* dustcake_table.h -- C ABI of the dustcake SPH table reader (library `dustcake_table`).
 *
 * Reads a `porous-aggregate-table` file (schema 2.x or 1.x, see docs/table-format.md) written by dustcake and
 * evaluates its quantities (compressive strength, bulk modulus, sound speed, ...) at a filling factor phi
 * or a density rho = phi * rho_s by monotone cubic (PCHIP) interpolation in (ln phi, ln q).
 *
 * Lifetime: a table returned by dustcake_table_open() lives until dustcake_table_close(); every pointer
 * the table hands out (names, units, flat buffer) is valid until then.
 * Thread safety: a table is immutable after open, so every eval/lookup function may be called from any
 * number of threads at once. Opening is serialised inside the library (one mutex around the HDF5 calls);
 * a caller that also uses HDF5 from other threads needs a thread-safe HDF5 build.
 * Errors are returned as negative codes (dustcake_strerror() gives the text); the library never exits,
 * never prints and never throws across this interface.
 * Stability: the functions and constants below are stable within a major version of dustcake_version().
 * SI units throughout: phi [1], rho [kg m^-3], values in the unit of the quantity (dustcake_table_quantity_unit).
 */
#ifndef DUSTCAKE_TABLE_H
#define DUSTCAKE_TABLE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DUSTCAKE_TABLE_SCHEMA "porous-aggregate-table"
#define DUSTCAKE_TABLE_SCHEMA_MAJOR 2     /* the version written by this dustcake */
#define DUSTCAKE_TABLE_SCHEMA_MAJOR_MIN 1 /* oldest major version read; others are refused. 1.x files are read with
                                             their tensile_strength as "tensile_strength_isotropic" and their
                                             shear_strength as "shear_strength_von_mises" (the 2.x names) */

/* Non-negative results of the eval functions: a bit set of flags (0 = inside the validated range). */
#define DUSTCAKE_FLAG_BELOW_VALID 1 /* phi < valid_phi[0]: value from model/extrapolated table points */
#define DUSTCAKE_FLAG_ABOVE_VALID 2 /* phi > valid_phi[1] */
#define DUSTCAKE_FLAG_BELOW_GRID 4  /* phi < grid[0]: the quantity's below_range policy was applied */
#define DUSTCAKE_FLAG_ABOVE_GRID 8  /* phi > grid[N-1]: the above_range policy was applied */
#define DUSTCAKE_FLAG_LOWER_BOUND 16 /* the value rests on a table point that is only a lower bound (e.g. a
                                        strength taken before its peak): the true value is at least this */
#define DUSTCAKE_FLAG_UPPER_BOUND 32 /* the value rests on a table point that is only an upper bound (e.g. a
                                        sound speed capped at the chain bound) */

/* Error codes (negative). */
#define DUSTCAKE_OK 0
#define DUSTCAKE_ERR_IO (-1)              /* file missing/unreadable, truncated or not HDF5/CSV */
#define DUSTCAKE_ERR_SCHEMA (-2)          /* not a porous-aggregate-table file */
#define DUSTCAKE_ERR_SCHEMA_VERSION (-3)  /* unsupported schema major version */
#define DUSTCAKE_ERR_MISSING (-4)         /* a required group, dataset or attribute is missing */
#define DUSTCAKE_ERR_GRID (-5)            /* grid not strictly increasing in (0,1) or rho/alpha inconsistent */
#define DUSTCAKE_ERR_NONFINITE (-6)       /* NaN or Inf in a dataset */
#define DUSTCAKE_ERR_VALUE (-7)           /* a value breaks a load rule (Sigma<=0, Sigma decreasing, ...) */
#define DUSTCAKE_ERR_FORMAT (-8)          /* wrong type/shape/size of a dataset or attribute, bad keyword */
#define DUSTCAKE_ERR_UNKNOWN_QUANTITY (-9)
#define DUSTCAKE_ERR_OUT_OF_RANGE (-10)   /* phi outside the grid and the policy is "error" */
#define DUSTCAKE_ERR_ARGUMENT (-11)       /* null pointer, phi <= 0 or not finite */
#define DUSTCAKE_ERR_NO_SIGMA (-12)       /* the quantity carries no uncertainty */
#define DUSTCAKE_ERR_NOMEM (-13)

/* Interpolation kinds (dustcake_quantity_view.interp); file keyword in brackets. */
#define DUSTCAKE_INTERP_PCHIP_LOGLOG 0  /* "pchip_loglog": PCHIP in (ln phi, ln q), q > 0 */
#define DUSTCAKE_INTERP_LINEAR_LOGLOG 1 /* "linear_loglog": piecewise power law */
#define DUSTCAKE_INTERP_PCHIP_LINEAR 2  /* "pchip_linear": PCHIP in (phi, q), any sign */
#define DUSTCAKE_INTERP_LINEAR 3        /* "linear" */

/* Out-of-grid policies; file keyword in brackets. */
#define DUSTCAKE_POLICY_CLAMP 0              /* "clamp": end value, derivative 0 */
#define DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG 1 /* "extrapolate_loglog": power law with the end slope */
#define DUSTCAKE_POLICY_INF 2                /* "inf": +infinity, derivative 0 */
#define DUSTCAKE_POLICY_ERROR 3              /* "error": DUSTCAKE_ERR_OUT_OF_RANGE, values NaN */

/* One quantity inside the flat buffer (plain data: copy it to a device with the buffer).
 * Offsets count doubles from the start of the buffer; each array has n entries. */
typedef struct dustcake_quantity_view {
  int32_t n;             /* grid points (>= 2) */
  int32_t interp;        /* DUSTCAKE_INTERP_* */
  int32_t below, above;  /* DUSTCAKE_POLICY_* outside [phi[0], phi[n-1]] */
  int32_t has_sigma;     /* 1 if off_sigma is valid */
  double valid_lo, valid_hi; /* valid_phi range [1] */
  int64_t off_phi;       /* grid phi (shared by all quantities) */
  int64_t off_x;         /* abscissa: ln phi (log kinds) or phi */
  int64_t off_q;         /* values q [unit] */
  int64_t off_y;         /* ordinate: ln q (log kinds) or q */
  int64_t off_d;         /* PCHIP slopes dy/dx at the nodes, computed at load */
  int64_t off_sigma;     /* 1-sigma uncertainty [unit], or -1 */
} dustcake_quantity_view;

typedef struct dustcake_table dustcake_table;

/* Opens an HDF5 (.h5) or CSV (.csv, by content) table. Returns NULL on failure with *err set
 * (err may be NULL). */
dustcake_table* dustcake_table_open(const char* path, int* err);
/* As dustcake_table_open, and writes a detailed message ("dataset /grid/phi: not strictly increasing
 * at index 3 (0.2 >= 0.2)") into msg (msg_size bytes, NUL-terminated; may be NULL). */
dustcake_table* dustcake_table_open_ex(const char* path, int* err, char* msg, size_t msg_size);
void dustcake_table_close(dustcake_table* t);

/* Quantity index by name ("compressive_strength"), or DUSTCAKE_ERR_UNKNOWN_QUANTITY. */
int dustcake_table_quantity(const dustcake_table* t, const char* name);
int dustcake_table_n_quantities(const dustcake_table* t);
const char* dustcake_table_quantity_name(const dustcake_table* t, int q); /* NULL if q is invalid */
const char* dustcake_table_quantity_unit(const dustcake_table* t, int q); /* UDUNITS text, e.g. "Pa" */
int dustcake_table_valid_range(const dustcake_table* t, int q, double* phi_lo, double* phi_hi);
/* The grid (filling factors, strictly increasing). */
int dustcake_table_grid(const dustcake_table* t, const double** phi, int* n);
double dustcake_table_matrix_density(const dustcake_table* t); /* rho_s [kg m^-3] */
const char* dustcake_table_material(const dustcake_table* t);   /* material name */
const char* dustcake_table_generator(const dustcake_table* t);  /* "dustcake <version> <git-sha>" */
const char* dustcake_table_schema_version(const dustcake_table* t);
/* Initial structure of the simulated samples: "rbd", "bpca", "bcca", or "" when the file does not record it
 * (schema 1.x files: taken from /material preparation when that names one of them). */
const char* dustcake_table_initial_structure(const dustcake_table* t);

/* q(phi) and dq/dphi (dval may be NULL). Returns flags (>= 0: DUSTCAKE_FLAG_* bits, including the bound bits of
 * the file's <q>_bound points) or a negative error code. */
int dustcake_table_eval(const dustcake_table* t, int q, double phi, double* val, double* dval);
/* q(rho) and dq/drho, phi = rho / rho_s. */
int dustcake_table_eval_rho(const dustcake_table* t, int q, double rho, double* val, double* dval_drho);
/* n evaluations; dval and flags may be NULL. Returns the first negative code met, otherwise the OR of
 * all flags. Every entry is written (NaN for entries that failed). */
int dustcake_table_eval_n(const dustcake_table* t, int q, size_t n, const double* phi, double* val, double* dval,
                          int* flags);
/* 1-sigma uncertainty at phi: linear in phi between nodes, end value outside the grid. */
int dustcake_table_sigma(const dustcake_table* t, int q, double phi, double* sigma);

/* Every array of every quantity in one contiguous buffer (for one device copy) plus the views.
 * The pointers are owned by the table. */
int dustcake_table_flat(const dustcake_table* t, const double** buffer, size_t* n_doubles,
                        const dustcake_quantity_view** views, int* n_views);

const char* dustcake_strerror(int code);
const char* dustcake_version(void); /* version of this reader library, e.g. "0.1.0" */

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* DUSTCAKE_TABLE_H */
