! Fortran 2003 bindings (ISO_C_BINDING) of the whole C ABI of the dustcake table reader (dustcake_table.h):
! every function and constant, the quantity-view type, and Fortran helpers for strings and arrays.
! Usage:
!   use dustcake_table_mod
!   type(c_ptr) :: t
!   integer(c_int) :: err, q, rc
!   real(c_double) :: s, ds
!   character(len=:), allocatable :: msg
!   t = dustcake_table_open_msg("silica.h5", err, msg)        ! or dustcake_table_open(f_c_string(...), err)
!   q = dustcake_table_quantity(t, f_c_string("compressive_strength"))
!   rc = dustcake_table_eval(t, q, 0.2_c_double, s, ds)      ! rc < 0: error; else DUSTCAKE_FLAG_* bits
!   print *, dustcake_table_quantity_name_f(t, q), " [", dustcake_table_quantity_unit_f(t, q), "]"
!   call dustcake_table_close(t)
! Quantity indices are 0-based as in C. Link with dustcake::dustcake_table (CMake) or
! `pkg-config --libs dustcake_table`; the C++ runtime comes with them.
module dustcake_table_mod
  use, intrinsic :: iso_c_binding
  implicit none
  private :: c_strlen_

  ! Flags (non-negative results of the eval functions)
  integer(c_int), parameter :: DUSTCAKE_FLAG_BELOW_VALID = 1, DUSTCAKE_FLAG_ABOVE_VALID = 2
  integer(c_int), parameter :: DUSTCAKE_FLAG_BELOW_GRID = 4, DUSTCAKE_FLAG_ABOVE_GRID = 8
  integer(c_int), parameter :: DUSTCAKE_FLAG_LOWER_BOUND = 16, DUSTCAKE_FLAG_UPPER_BOUND = 32
  ! Error codes
  integer(c_int), parameter :: DUSTCAKE_OK = 0, DUSTCAKE_ERR_IO = -1, DUSTCAKE_ERR_SCHEMA = -2
  integer(c_int), parameter :: DUSTCAKE_ERR_SCHEMA_VERSION = -3, DUSTCAKE_ERR_MISSING = -4, DUSTCAKE_ERR_GRID = -5
  integer(c_int), parameter :: DUSTCAKE_ERR_NONFINITE = -6, DUSTCAKE_ERR_VALUE = -7, DUSTCAKE_ERR_FORMAT = -8
  integer(c_int), parameter :: DUSTCAKE_ERR_UNKNOWN_QUANTITY = -9, DUSTCAKE_ERR_OUT_OF_RANGE = -10
  integer(c_int), parameter :: DUSTCAKE_ERR_ARGUMENT = -11, DUSTCAKE_ERR_NO_SIGMA = -12, DUSTCAKE_ERR_NOMEM = -13
  integer(c_int), parameter :: DUSTCAKE_ERR_CHECKSUM = -14
  ! Interpolation kinds and range policies (dustcake_quantity_view%interp, %below, %above)
  integer(c_int32_t), parameter :: DUSTCAKE_INTERP_PCHIP_LOGLOG = 0, DUSTCAKE_INTERP_LINEAR_LOGLOG = 1
  integer(c_int32_t), parameter :: DUSTCAKE_INTERP_PCHIP_LINEAR = 2, DUSTCAKE_INTERP_LINEAR = 3
  integer(c_int32_t), parameter :: DUSTCAKE_POLICY_CLAMP = 0, DUSTCAKE_POLICY_EXTRAPOLATE_LOGLOG = 1
  integer(c_int32_t), parameter :: DUSTCAKE_POLICY_INF = 2, DUSTCAKE_POLICY_ERROR = 3
  integer(c_int), parameter :: DUSTCAKE_TABLE_SCHEMA_MAJOR = 2, DUSTCAKE_TABLE_SCHEMA_MAJOR_MIN = 1

  !> One quantity inside the flat buffer (dustcake_quantity_view); offsets count doubles from the start.
  type, bind(C) :: dustcake_quantity_view
    integer(c_int32_t) :: n, interp, below, above, has_sigma
    real(c_double) :: valid_lo, valid_hi
    integer(c_int64_t) :: off_phi, off_x, off_q, off_y, off_d, off_sigma
  end type

  interface
    function dustcake_table_open(path, err) bind(C, name="dustcake_table_open") result(t)
      import :: c_ptr, c_char, c_int
      character(kind=c_char), dimension(*), intent(in) :: path
      integer(c_int), intent(out) :: err
      type(c_ptr) :: t
    end function
    function dustcake_table_open_ex(path, err, msg, msg_size) bind(C, name="dustcake_table_open_ex") result(t)
      import :: c_ptr, c_char, c_int, c_size_t
      character(kind=c_char), dimension(*), intent(in) :: path
      integer(c_int), intent(out) :: err
      character(kind=c_char), dimension(*), intent(out) :: msg
      integer(c_size_t), value :: msg_size
      type(c_ptr) :: t
    end function
    subroutine dustcake_table_close(t) bind(C, name="dustcake_table_close")
      import :: c_ptr
      type(c_ptr), value :: t
    end subroutine
    function dustcake_table_quantity(t, name) bind(C, name="dustcake_table_quantity") result(q)
      import :: c_ptr, c_char, c_int
      type(c_ptr), value :: t
      character(kind=c_char), dimension(*), intent(in) :: name
      integer(c_int) :: q
    end function
    function dustcake_table_n_quantities(t) bind(C, name="dustcake_table_n_quantities") result(n)
      import :: c_ptr, c_int
      type(c_ptr), value :: t
      integer(c_int) :: n
    end function
    function dustcake_table_quantity_name(t, q) bind(C, name="dustcake_table_quantity_name") result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: t
      integer(c_int), value :: q
      type(c_ptr) :: s
    end function
    function dustcake_table_quantity_unit(t, q) bind(C, name="dustcake_table_quantity_unit") result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: t
      integer(c_int), value :: q
      type(c_ptr) :: s
    end function
    function dustcake_table_valid_range(t, q, lo, hi) bind(C, name="dustcake_table_valid_range") result(rc)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: t
      integer(c_int), value :: q
      real(c_double), intent(out) :: lo, hi
      integer(c_int) :: rc
    end function
    function dustcake_table_grid(t, phi, n) bind(C, name="dustcake_table_grid") result(rc)
      import :: c_ptr, c_int
      type(c_ptr), value :: t
      type(c_ptr), intent(out) :: phi
      integer(c_int), intent(out) :: n
      integer(c_int) :: rc
    end function
    function dustcake_table_matrix_density(t) bind(C, name="dustcake_table_matrix_density") result(rho_s)
      import :: c_ptr, c_double
      type(c_ptr), value :: t
      real(c_double) :: rho_s
    end function
    function dustcake_table_material(t) bind(C, name="dustcake_table_material") result(s)
      import :: c_ptr
      type(c_ptr), value :: t
      type(c_ptr) :: s
    end function
    function dustcake_table_initial_structure(t) bind(C, name="dustcake_table_initial_structure") result(s)
      import :: c_ptr
      type(c_ptr), value :: t
      type(c_ptr) :: s
    end function
    function dustcake_table_generator(t) bind(C, name="dustcake_table_generator") result(s)
      import :: c_ptr
      type(c_ptr), value :: t
      type(c_ptr) :: s
    end function
    function dustcake_table_schema_version(t) bind(C, name="dustcake_table_schema_version") result(s)
      import :: c_ptr
      type(c_ptr), value :: t
      type(c_ptr) :: s
    end function
    function dustcake_table_checksum_verified(t) bind(C, name="dustcake_table_checksum_verified") result(v)
      import :: c_ptr, c_int
      type(c_ptr), value :: t
      integer(c_int) :: v
    end function
    function dustcake_table_eval(t, q, phi, val, dval) bind(C, name="dustcake_table_eval") result(rc)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: t
      integer(c_int), value :: q
      real(c_double), value :: phi
      real(c_double), intent(out) :: val, dval
      integer(c_int) :: rc
    end function
    function dustcake_table_eval_rho(t, q, rho, val, dval) bind(C, name="dustcake_table_eval_rho") result(rc)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: t
      integer(c_int), value :: q
      real(c_double), value :: rho
      real(c_double), intent(out) :: val, dval
      integer(c_int) :: rc
    end function
    function dustcake_table_eval_n(t, q, n, phi, val, dval, flags) bind(C, name="dustcake_table_eval_n") result(rc)
      import :: c_ptr, c_int, c_double, c_size_t
      type(c_ptr), value :: t
      integer(c_int), value :: q
      integer(c_size_t), value :: n
      real(c_double), intent(in) :: phi(*)
      real(c_double), intent(out) :: val(*), dval(*)
      integer(c_int), intent(out) :: flags(*)
      integer(c_int) :: rc
    end function
    function dustcake_table_sigma(t, q, phi, sigma) bind(C, name="dustcake_table_sigma") result(rc)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: t
      integer(c_int), value :: q
      real(c_double), value :: phi
      real(c_double), intent(out) :: sigma
      integer(c_int) :: rc
    end function
    function dustcake_table_flat(t, buffer, n_doubles, views, n_views) bind(C, name="dustcake_table_flat") result(rc)
      import :: c_ptr, c_int, c_size_t
      type(c_ptr), value :: t
      type(c_ptr), intent(out) :: buffer, views
      integer(c_size_t), intent(out) :: n_doubles
      integer(c_int), intent(out) :: n_views
      integer(c_int) :: rc
    end function
    function dustcake_strerror_c(code) bind(C, name="dustcake_strerror") result(s)
      import :: c_int, c_ptr
      integer(c_int), value :: code
      type(c_ptr) :: s
    end function
    function dustcake_version_c() bind(C, name="dustcake_version") result(s)
      import :: c_ptr
      type(c_ptr) :: s
    end function
    function c_strlen_(s) bind(C, name="strlen") result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: n
    end function
  end interface
contains
  !> NUL-terminated copy of a Fortran string, for the path/name arguments.
  function f_c_string(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=len_trim(s) + 1) :: c
    c = trim(s) // c_null_char
  end function

  !> A C string owned by the library (or a table) as a Fortran string ("" for a null pointer).
  function c_f_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: n
    if (.not. c_associated(p)) then
      s = ""
      return
    end if
    n = int(c_strlen_(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    if (n > 0) s = transfer(chars(1:n), s)
  end function

  !> dustcake_strerror(code) as a Fortran string.
  function dustcake_strerror(code) result(msg)
    integer(c_int), intent(in) :: code
    character(len=:), allocatable :: msg
    msg = c_f_string(dustcake_strerror_c(code))
  end function

  !> dustcake_version() as a Fortran string.
  function dustcake_version() result(v)
    character(len=:), allocatable :: v
    v = c_f_string(dustcake_version_c())
  end function

  !> dustcake_table_open_ex with a Fortran path and the detailed message as a Fortran string.
  function dustcake_table_open_msg(path, err, msg) result(t)
    character(len=*), intent(in) :: path
    integer(c_int), intent(out) :: err
    character(len=:), allocatable, intent(out) :: msg
    type(c_ptr) :: t
    character(kind=c_char) :: buf(1024)
    integer :: n
    buf = c_null_char
    t = dustcake_table_open_ex(f_c_string(path), err, buf, int(size(buf), c_size_t))
    n = 0
    do while (n < size(buf))
      if (buf(n + 1) == c_null_char) exit
      n = n + 1
    end do
    allocate(character(len=n) :: msg)
    if (n > 0) msg = transfer(buf(1:n), msg)
  end function

  function dustcake_table_quantity_name_f(t, q) result(s)
    type(c_ptr), intent(in) :: t
    integer(c_int), intent(in) :: q
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_quantity_name(t, q))
  end function

  function dustcake_table_quantity_unit_f(t, q) result(s)
    type(c_ptr), intent(in) :: t
    integer(c_int), intent(in) :: q
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_quantity_unit(t, q))
  end function

  function dustcake_table_material_f(t) result(s)
    type(c_ptr), intent(in) :: t
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_material(t))
  end function

  !> The initial structure of the simulated samples: "rbd", "bpca", "bcca", or "" when the file records none.
  function dustcake_table_initial_structure_f(t) result(s)
    type(c_ptr), intent(in) :: t
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_initial_structure(t))
  end function

  function dustcake_table_generator_f(t) result(s)
    type(c_ptr), intent(in) :: t
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_generator(t))
  end function

  function dustcake_table_schema_version_f(t) result(s)
    type(c_ptr), intent(in) :: t
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_schema_version(t))
  end function

  !> The grid as a Fortran pointer array (owned by the table; valid until dustcake_table_close).
  function dustcake_table_grid_f(t, phi) result(rc)
    type(c_ptr), intent(in) :: t
    real(c_double), pointer, intent(out) :: phi(:)
    integer(c_int) :: rc, n
    type(c_ptr) :: p
    rc = dustcake_table_grid(t, p, n)
    nullify(phi)
    if (rc == DUSTCAKE_OK) call c_f_pointer(p, phi, [n])
  end function

  !> The flat buffer and the quantity views as Fortran pointer arrays (owned by the table).
  function dustcake_table_flat_f(t, buffer, views) result(rc)
    type(c_ptr), intent(in) :: t
    real(c_double), pointer, intent(out) :: buffer(:)
    type(dustcake_quantity_view), pointer, intent(out) :: views(:)
    integer(c_int) :: rc, nv
    integer(c_size_t) :: nd
    type(c_ptr) :: pb, pv
    rc = dustcake_table_flat(t, pb, nd, pv, nv)
    nullify(buffer, views)
    if (rc /= DUSTCAKE_OK) return
    call c_f_pointer(pb, buffer, [nd])
    call c_f_pointer(pv, views, [nv])
  end function
end module dustcake_table_mod
