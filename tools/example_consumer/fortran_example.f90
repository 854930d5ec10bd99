! Fortran consumer of the dustcake table reader (Phantom-style bind(C) use), exercising the whole module:
!   dustcake_fortran_example TABLE
! Prints the table's metadata and Sigma, dSigma/dphi at a few filling factors, and checks every entry point
! against another (batched vs single, rho vs phi, flat buffer vs eval at the nodes, an error path); exit 1 on
! any disagreement, "ok" at the end.
program fortran_example
  use dustcake_table_mod
  implicit none
  character(len=1024) :: path
  character(len=:), allocatable :: msg
  type(c_ptr) :: t, bad
  integer(c_int) :: err, q, rc, i, nq, k
  real(c_double) :: v, d, v2, d2, lo, hi, rho_s, sig
  real(c_double) :: phis(5), vals(5), dvals(5)
  integer(c_int) :: flags(5)
  real(c_double), pointer :: grid(:), buffer(:)
  type(dustcake_quantity_view), pointer :: views(:)

  call get_command_argument(1, path)
  ! An error path: a missing file gives a code and a message.
  bad = dustcake_table_open_msg("/nonexistent/table.h5", err, msg)
  if (c_associated(bad) .or. err /= DUSTCAKE_ERR_IO .or. len(msg) == 0) call fail("error path")

  t = dustcake_table_open_msg(trim(path), err, msg)
  if (.not. c_associated(t)) then
    print '(a,a,a,a)', 'fortran_example: ', dustcake_strerror(err), ': ', msg
    stop 1
  end if
  print '(a,a,a,a,a,a)', 'reader ', dustcake_version(), ', schema ', dustcake_table_schema_version_f(t), &
      ', material ', dustcake_table_material_f(t)
  print '(a,a,a,i0)', 'generator ', dustcake_table_generator_f(t), ', checksum verified ', &
      dustcake_table_checksum_verified(t)
  rho_s = dustcake_table_matrix_density(t)
  if (.not. (rho_s > 0)) call fail("matrix density")
  nq = dustcake_table_n_quantities(t)
  if (nq < 1) call fail("n_quantities")
  do k = 0, nq - 1
    rc = dustcake_table_valid_range(t, k, lo, hi)
    if (rc /= DUSTCAKE_OK .or. .not. (lo < hi)) call fail("valid_range")
    print '(a,a,a,a,a,f6.3,a,f6.3)', '  ', dustcake_table_quantity_name_f(t, k), ' [', &
        dustcake_table_quantity_unit_f(t, k), '] valid ', lo, ' .. ', hi
  end do
  if (dustcake_table_quantity(t, f_c_string("no_such_quantity")) /= DUSTCAKE_ERR_UNKNOWN_QUANTITY) call fail("unknown")

  q = dustcake_table_quantity(t, f_c_string("compressive_strength"))
  if (q < 0) call fail("compressive_strength")
  phis = [0.1_c_double, 0.2_c_double, 0.3_c_double, 0.4_c_double, 0.5_c_double]
  rc = dustcake_table_eval_n(t, q, int(5, c_size_t), phis, vals, dvals, flags)
  if (rc < 0) call fail("eval_n")
  do i = 1, 5
    rc = dustcake_table_eval(t, q, phis(i), v, d)
    if (rc < 0 .or. v /= vals(i) .or. d /= dvals(i) .or. rc /= flags(i)) call fail("eval vs eval_n")
    rc = dustcake_table_eval_rho(t, q, phis(i) * rho_s, v2, d2)
    if (rc < 0 .or. abs(v2 - v) > 1e-12_c_double * abs(v) .or. abs(d2 * rho_s - d) > 1e-9_c_double * abs(d)) &
        call fail("eval_rho vs eval")
    rc = dustcake_table_sigma(t, q, phis(i), sig)
    if (rc /= DUSTCAKE_OK .and. rc /= DUSTCAKE_ERR_NO_SIGMA) call fail("sigma")
    print '(a,f5.2,a,es24.17,a,i0)', 'phi = ', phis(i), '  Sigma = ', v, ' Pa  flags ', flags(i)
  end do

  ! The grid and the flat buffer: at every node the stored value is returned exactly.
  if (dustcake_table_grid_f(t, grid) /= DUSTCAKE_OK .or. size(grid) < 2) call fail("grid")
  if (dustcake_table_flat_f(t, buffer, views) /= DUSTCAKE_OK .or. size(views) /= nq) call fail("flat")
  if (views(q + 1)%n /= size(grid) .or. views(q + 1)%interp < DUSTCAKE_INTERP_PCHIP_LOGLOG) call fail("view")
  do i = 1, size(grid)
    rc = dustcake_table_eval(t, q, grid(i), v, d)
    if (rc < 0 .or. v /= buffer(views(q + 1)%off_q + i)) call fail("flat buffer vs eval at a node")
    if (buffer(views(q + 1)%off_phi + i) /= grid(i)) call fail("flat grid")
  end do
  call dustcake_table_close(t)
  print '(a)', 'ok'
contains
  subroutine fail(what)
    character(len=*), intent(in) :: what
    print '(a,a)', 'fortran_example: FAILED: ', what
    stop 1
  end subroutine
end program fortran_example
