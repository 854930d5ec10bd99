! Fortran 2003 bindings (ISO_C_BINDING) of the dustcake table reader's C ABI (dustcake_table.h).
! Usage:
!   use dustcake_table_mod
!   type(c_ptr) :: t
!   integer(c_int) :: err, q, rc
!   real(c_double) :: s, ds
!   t = dustcake_table_open(f_c_string("silica.h5"), err)
!   q = dustcake_table_quantity(t, f_c_string("compressive_strength"))
!   rc = dustcake_table_eval(t, q, 0.2_c_double, s, ds)      ! rc < 0: error; else DUSTCAKE_FLAG_* bits
!   call dustcake_table_close(t)
! Quantity indices are 0-based as in C. Link with dustcake::dustcake_table (and the C++ runtime).
module dustcake_table_mod
  use, intrinsic :: iso_c_binding
  implicit none
  integer(c_int), parameter :: DUSTCAKE_FLAG_BELOW_VALID = 1, DUSTCAKE_FLAG_ABOVE_VALID = 2
  integer(c_int), parameter :: DUSTCAKE_FLAG_BELOW_GRID = 4, DUSTCAKE_FLAG_ABOVE_GRID = 8
  integer(c_int), parameter :: DUSTCAKE_FLAG_LOWER_BOUND = 16, DUSTCAKE_FLAG_UPPER_BOUND = 32
  interface
    function dustcake_table_open(path, err) bind(C, name="dustcake_table_open") result(t)
      import :: c_ptr, c_char, c_int
      character(kind=c_char), dimension(*), intent(in) :: path
      integer(c_int), intent(out) :: err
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
    function dustcake_table_matrix_density(t) bind(C, name="dustcake_table_matrix_density") result(rho_s)
      import :: c_ptr, c_double
      type(c_ptr), value :: t
      real(c_double) :: rho_s
    end function
    function dustcake_table_initial_structure_c(t) bind(C, name="dustcake_table_initial_structure") result(s)
      import :: c_ptr
      type(c_ptr), value :: t
      type(c_ptr) :: s
    end function
    function dustcake_strerror_c(code) bind(C, name="dustcake_strerror") result(s)
      import :: c_int, c_ptr
      integer(c_int), value :: code
      type(c_ptr) :: s
    end function
  end interface
contains
  !> NUL-terminated copy of a Fortran string, for the path/name arguments.
  function f_c_string(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=len_trim(s) + 1) :: c
    c = trim(s) // c_null_char
  end function
  !> A NUL-terminated C string (at most 256 characters) as a Fortran string; "" for a null pointer.
  function c_f_string(cp) result(msg)
    type(c_ptr), intent(in) :: cp
    character(len=:), allocatable :: msg
    character(kind=c_char), pointer :: p(:)
    integer :: n
    if (.not. c_associated(cp)) then
      allocate(character(len=0) :: msg)
      return
    end if
    call c_f_pointer(cp, p, [256])
    n = 0
    do while (n < 256)
      if (p(n + 1) == c_null_char) exit
      n = n + 1
    end do
    allocate(character(len=n) :: msg)
    msg = transfer(p(1:n), msg)
  end function
  !> dustcake_strerror(code) as a Fortran string.
  function dustcake_strerror(code) result(msg)
    integer(c_int), intent(in) :: code
    character(len=:), allocatable :: msg
    msg = c_f_string(dustcake_strerror_c(code))
  end function
  !> dustcake_table_initial_structure(t) as a Fortran string ("rbd", "bpca", "bcca" or "").
  function dustcake_table_initial_structure(t) result(s)
    type(c_ptr), intent(in) :: t
    character(len=:), allocatable :: s
    s = c_f_string(dustcake_table_initial_structure_c(t))
  end function
end module dustcake_table_mod
