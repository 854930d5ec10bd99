! Fortran consumer of the dustcake table reader (Phantom-style bind(C) use):
!   dustcake_fortran_example TABLE
! Prints Sigma and dSigma/dphi at a few filling factors and checks the batched call agrees; exit 1 on error.
program fortran_example
  use dustcake_table_mod
  implicit none
  character(len=1024) :: path
  type(c_ptr) :: t
  integer(c_int) :: err, q, rc, i
  real(c_double) :: v, d, phis(5), vals(5), dvals(5)
  integer(c_int) :: flags(5)
  call get_command_argument(1, path)
  t = dustcake_table_open(f_c_string(path), err)
  if (.not. c_associated(t)) then
    print '(a,a)', 'fortran_example: ', dustcake_strerror(err)
    stop 1
  end if
  q = dustcake_table_quantity(t, f_c_string("compressive_strength"))
  if (q < 0) stop 1
  phis = [0.1_c_double, 0.2_c_double, 0.3_c_double, 0.4_c_double, 0.5_c_double]
  rc = dustcake_table_eval_n(t, q, int(5, c_size_t), phis, vals, dvals, flags)
  if (rc < 0) stop 1
  do i = 1, 5
    rc = dustcake_table_eval(t, q, phis(i), v, d)
    if (rc < 0 .or. v /= vals(i) .or. d /= dvals(i)) stop 1
    print '(a,f5.2,a,es24.17,a,i0)', 'phi = ', phis(i), '  Sigma = ', v, ' Pa  flags ', rc
  end do
  call dustcake_table_close(t)
  print '(a)', 'ok'
end program fortran_example
