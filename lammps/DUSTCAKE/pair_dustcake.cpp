/* ----------------------------------------------------------------------
   pair_style dustcake (see pair_dustcake.h and README.md in this folder).

   The step of dustcake's embedded engine (lib/dustcake/nbody/system.cpp, System::step), and where each part
   happens here. Velocity Verlet is fix nve/sphere's:
     1. v_sync = v                                   FixDustcakeEvents::end_of_step / setup (previous step)
     2. half kick, drift                             fix nve/sphere initial_integrate
     3. rotate the contact pointers by dt w_half     compute(), pass A (fm::step_rotation once per atom and
        (per-grain quaternion), advance the rate       step, fm::turn, fm::normal_of, ContactFunctions::advance:
        histories (twisting angle)                     the engine's own arithmetic); the contacts of the step
                                                       are gathered for pass C
     4. ruptures: the pair's normal energy at the    compute(), pass A (velocity take-backs accumulated in
        start of the step decides; take back the       the fix, summed onto the owners and sent to the
        half kick of the tangential springs            ghosts in pass B)
     5. formations (delta >= onset), asperity energy compute(), pass A
     6. forces: plastic pointer updates first, then  compute(), pass C over the gathered contacts
        the springs, normal force and damping          (nb::ContactFunctions::evaluate: the per-contact code of
                                                       the engine's ContactKernel<Set>, from the registry)
     7. second half kick                             fix nve/sphere final_integrate
     8. event impulses (pair energy at threshold)    end_of_step_events(), from FixDustcakeEvents::end_of_step
   Every contact is evaluated with the grain of the lower atom ID as grain 1 (the engine's i < j), so the
   per-contact history is stored in that orientation and copied unchanged when LAMMPS moves it to the
   partner (transfer_history). Units: SI only (units si), dustcake's internal system.
------------------------------------------------------------------------- */

// dustcake (C++20) and Eigen first: LAMMPS headers define macros.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "dustcake/contact/sticking.hpp"
#include "dustcake/contact/tangential.hpp"
#include "dustcake/contact/waves.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/nbody/contact_eval.hpp"
#include "dustcake/nbody/formulas.hpp"
#include "dustcake/nbody/registry.hpp"
#include "dustcake/nbody/system.hpp"

#include "pair_dustcake.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_dustcake_events.h"
#include "fix_neigh_history.h"
#include "fix_wall_dustcake.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
namespace dc = dustcake;
namespace nb = dustcake::nbody;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Layout of one contact's history in NEIGH_HISTORY (doubles), grain 1 = the lower atom ID.
enum : int {
  H_N1 = 0,      // contact pointer of grain 1 (lab frame) [1]
  H_N2 = 3,      // contact pointer of grain 2 [1]
  H_FT = 6,      // tangential force on grain 1 at the last evaluation [N]
  H_M1 = 9,      // torque on grain 1 [N m]
  H_M2 = 12,     // torque on grain 2 [N m]
  H_DELTA = 15,  // overlap at the last evaluation [m]
  H_FN = 16,     // elastic normal force at the last evaluation [N]
  H_UR = 17,     // rolling, sliding, twisting spring energies at the last evaluation [J]
  H_US = 18,
  H_UT = 19,
  H_SUB = 20     // the sub-models' own history (ContactModel offsets), nh doubles
};

// Cumulative tallies (pvector entries 5.. of `compute pair dustcake`, see README.md).
enum : int {
  T_ONSET, T_BREAKING, T_ROLLING, T_SLIDING, T_TWISTING, T_ASPERITY, T_DAMPING, T_EVENT,
  T_ONSETS, T_RUPTURES, T_CLAMPED, T_COUNT
};
constexpr int kElastic = 4;  // pvector 1-4: elastic normal, rolling, sliding, twisting energies [J]
constexpr int kExtra = kElastic + T_COUNT + 1;  // + current contact count

inline Eigen::Vector3d vec(const double *p) { return Eigen::Vector3d(p[0], p[1], p[2]); }
inline void put(double *p, const Eigen::Vector3d &v)
{
  p[0] = v[0];
  p[1] = v[1];
  p[2] = v[2];
}

}    // namespace

struct PairDustcake::Impl {
  nb::ModelConfig cfg;
  std::unique_ptr<nb::ContactModel> model;
  // The engine's per-contact code for this model (the registry's kernel for its sub-models, else generic).
  nb::ContactFunctions fns;
  std::vector<std::string> settings_args;     // as given, for restarts (without `contacts FILE`)
  // `contacts FILE`: listed contacts (atom ID pairs, lower first) formed at the next set-up when within the
  // rupture reach, stretched ones included (System's listed contacts); used once, then cleared.
  std::set<std::pair<long, long>> listed;
  std::vector<std::optional<dc::Material>> material;    // per type 1..ntypes
  std::vector<std::vector<std::string>> coeff_args;     // per type, for restarts
  std::string prescribed_group;
  int prescribed_bit = 0;
  int nh = 0;      // sub-model history doubles
  int dnum = 0;    // H_SUB + nh
  int ntypes = 0;
  bool events_restart_checked = false;

  struct Key {
    double r1, r2;
    int pt;
  };
  std::vector<std::vector<Key>> cache;    // [t1 * (ntypes + 1) + t2], (t1, r1) <= (t2, r2)

  struct Wall {    // a fix wall/dustcake, its material and its pair types (type, radius) -> pt
    FixWallDustcake *fix;
    dc::Material material;
    std::vector<std::vector<Key>> cache;
  };
  std::vector<Wall> walls;
  int wall_pair_type(Wall &w, int t, double r)
  {
    auto &v = w.cache[t];
    for (const auto &k : v)
      if (k.r1 == r) return k.pt;
    const int pt = model->add_pair_type(dc::contact::pair_properties(*material[t], r, w.material, kInf, cfg.pair_options));
    v.push_back(Key{r, kInf, pt});
    return pt;
  }

  // System::compute_forces for one contact: geometry g (g.fn set here), state s (pointer updates applied),
  // the cached values written to the history hh.
  struct Forces {
    Eigen::Vector3d F1;
    nb::TangentialResult t;
    double delta, d_roll, d_slide, d_twist, p_damp;
  };
  // (nb::ContactFunctions::evaluate: ContactKernel<Set>'s own per-contact code, devirtualised for the
  // registry's combinations.)
  Forces contact_forces(int pt, nb::ContactGeometry &g, nb::ContactState &s, double *hh) const
  {
    Forces r;
    r.delta = g.flat ? g.r1 - g.d : g.r1 + g.r2 - g.d;
    nb::ContactEval e;
    fns.evaluate(*model, pt, r.delta, model->normal().rupture_overlap(pt), g, s, e);
    r.F1 = e.F1;
    r.t = e.t;
    r.d_roll = e.d_roll;
    r.d_slide = e.d_slide;
    r.d_twist = e.d_twist;
    r.p_damp = e.pd;
    store(hh, s);
    put(hh + H_FT, r.t.F1);
    put(hh + H_M1, r.t.M1);
    put(hh + H_M2, r.t.M2);
    hh[H_DELTA] = r.delta;
    hh[H_FN] = e.fn;
    hh[H_UR] = e.u_roll;
    hh[H_US] = e.u_slide;
    hh[H_UT] = e.u_twist;
    return r;
  }

  struct Event {
    bool onset;
    int a, b;                  // local indices of grain 1 and grain 2
    Eigen::Vector3d n;         // unit normal from grain 1 to grain 2
    double u, K, fn_old, mu;   // see System::Event
    const double *hist;        // onset: the contact's history (fn of this step)
    bool count;                // this copy of the pair books tallies
  };
  std::vector<Event> pending;
  // The contacts of this step gathered by pass A in neighbour-list order (survivors and formations), so that
  // pass C visits the touching pairs only and reuses their geometry (positions do not change between passes).
  struct Live {
    int i, j, a, b, pt;
    double *hh;
    double d;
    Eigen::Vector3d n;
    bool count;
  };
  std::vector<Live> live;
  // This step's rotation (c, qv) of every atom, owned and ghost (the factors of turn_spin): each contact pointer
  // is turned by its grain's quaternion, as the engine does, instead of one series per pointer.
  std::vector<double> rot_c;
  std::vector<nb::fm::V3<double>> rot_q;
  // fm::step_rotation of atoms 0..n-1 spinning at w: four at a time through the series on four lanes (the same
  // bits lane by lane, as the engine's `spins`), the exact sine and cosine for the lanes beyond its range.
  void step_rotations(double **w, int n, double dt)
  {
    namespace fm = nb::fm;
    using nb::simd::Vd4;
    rot_c.resize(n);
    rot_q.resize(n);
    int k = 0;
    for (; k + 4 <= n; k += 4) {
      const fm::V3<Vd4> w4{Vd4{w[k][0], w[k + 1][0], w[k + 2][0], w[k + 3][0]},
                           Vd4{w[k][1], w[k + 1][1], w[k + 2][1], w[k + 3][1]},
                           Vd4{w[k][2], w[k + 1][2], w[k + 2][2], w[k + 3][2]}};
      Vd4 c;
      fm::V3<Vd4> qv;
      nb::simd::Vm4 big;
      fm::step_rotation_series(w4, dt, c, qv, big);
      for (int l = 0; l < 4; ++l) {
        if (big[l]) {
          fm::step_rotation(fm::V3<double>{w[k + l][0], w[k + l][1], w[k + l][2]}, dt, rot_c[k + l], rot_q[k + l]);
        } else {
          rot_c[k + l] = c[l];
          rot_q[k + l] = fm::V3<double>{qv.x[l], qv.y[l], qv.z[l]};
        }
      }
    }
    for (; k < n; ++k) fm::step_rotation(fm::V3<double>{w[k][0], w[k][1], w[k][2]}, dt, rot_c[k], rot_q[k]);
  }
  double tallies[T_COUNT] = {};
  double maxrad_type_max = 0;
  std::vector<double> maxrad;    // per type, all ranks

  int pair_type(int t1, double r1, int t2, double r2)
  {
    if (t1 > t2 || (t1 == t2 && r1 > r2)) {
      std::swap(t1, t2);
      std::swap(r1, r2);
    }
    auto &v = cache[t1 * (ntypes + 1) + t2];
    for (const auto &k : v)
      if (k.r1 == r1 && k.r2 == r2) return k.pt;
    const int pt = model->add_pair_type(
        dc::contact::pair_properties(*material[t1], r1, *material[t2], r2, cfg.pair_options));
    v.push_back(Key{r1, r2, pt});
    return pt;
  }

  // System::normal_energy: the linear continuation beyond rupture.
  double normal_energy(int pt, double delta) const
  {
    const nb::NormalModel &nm = model->normal();
    const double rupt = nm.rupture_overlap(pt);
    if (delta >= rupt) return nm.energy(pt, delta);
    double a, Fr;
    nm.evaluate(pt, rupt, a, Fr);
    return nm.energy(pt, rupt) + Fr * (delta - rupt);
  }

  void load(const double *h, nb::ContactState &s) const
  {
    s.n1 = vec(h + H_N1);
    s.n2 = vec(h + H_N2);
    s.anchor.setZero();
    s.hist.fill(0.0);
    for (int k = 0; k < nh; ++k) s.hist[k] = h[H_SUB + k];
  }
  void store(double *h, const nb::ContactState &s) const
  {
    put(h + H_N1, s.n1);
    put(h + H_N2, s.n2);
    for (int k = 0; k < nh; ++k) h[H_SUB + k] = s.hist[k];
  }
};

/* ---------------------------------------------------------------------- */

PairDustcake::PairDustcake(LAMMPS *lmp) : Pair(lmp), impl(new Impl), fix_history(nullptr), fix_events(nullptr)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  beyond_contact = 1;                 // a JKR contact outlives touching (down to -delta_c)
  nondefault_history_transfer = 1;    // history is kept in the lower-ID orientation: copied as is
  nextra = kExtra;
  pvector = new double[nextra];
  for (int k = 0; k < nextra; ++k) pvector[k] = 0.0;
  // NEIGH_HISTORY's size is known at init: a placeholder keeps the position of the pair_style command in
  // the fix list. DUSTCAKE_EVENTS exists from here on, so that dumps and computes can name its per-atom output.
  modify->add_fix("NEIGH_HISTORY_DUSTCAKE_DUMMY all DUMMY");
  fix_events = (FixDustcakeEvents *) modify->add_fix("DUSTCAKE_EVENTS all DUSTCAKE_EVENTS", 1);
  fix_events->pair = this;
}

PairDustcake::~PairDustcake()
{
  delete[] pvector;
  if (modify->find_fix("NEIGH_HISTORY_DUSTCAKE_DUMMY") >= 0) modify->delete_fix("NEIGH_HISTORY_DUSTCAKE_DUMMY");
  if (modify->find_fix("NEIGH_HISTORY_DUSTCAKE") >= 0) modify->delete_fix("NEIGH_HISTORY_DUSTCAKE");
  if (modify->find_fix("DUSTCAKE_EVENTS") >= 0) modify->delete_fix("DUSTCAKE_EVENTS");
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  delete impl;
}

void PairDustcake::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  impl->ntypes = n;
  impl->material.assign(n + 1, std::nullopt);
  impl->coeff_args.assign(n + 1, {});
  impl->cache.assign((n + 1) * (n + 1), {});
  impl->maxrad.assign(n + 1, 0.0);
}

/* ----------------------------------------------------------------------
   pair_style dustcake [model NAME] [normal|damping|rolling|sliding|twisting|asperity KEYWORD]
                       [twisting_modulus half-shear|effective] [rolling_critical material|krijt2014]
                       [hertz_prefactor hertz|pd08-printed] [damping_decay F] [damping_periods N]
                       [prescribed GROUP]
------------------------------------------------------------------------- */

void PairDustcake::settings(int narg, char **arg)
{
  impl->settings_args.clear();
  impl->listed.clear();
  for (int k = 0; k < narg; ++k) {
    if (std::strcmp(arg[k], "contacts") != 0 || k + 1 >= narg) {
      impl->settings_args.emplace_back(arg[k]);
      continue;
    }
    // contacts FILE: lines "id1 id2" ('#' comments); read by every rank (the pairs of any rank may be listed).
    const std::string path = arg[++k];
    std::ifstream in(path);
    if (!in) error->all(FLERR, "pair_style dustcake: cannot read contacts file {}", path);
    std::string line;
    while (std::getline(in, line)) {
      const auto h = line.find('#');
      if (h != std::string::npos) line.erase(h);
      std::istringstream ls(line);
      long a = 0, b = 0;
      if (!(ls >> a)) continue;
      if (!(ls >> b) || a < 1 || b < 1 || a == b)
        error->all(FLERR, "pair_style dustcake: contacts file {}: bad line '{}' (expected two atom IDs)", path, line);
      impl->listed.insert({std::min(a, b), std::max(a, b)});
    }
  }
  apply_settings();
}

void PairDustcake::apply_settings()
{
  const auto &a = impl->settings_args;
  nb::ModelConfig cfg;    // a default-constructed ModelConfig: the elastic preset (`model default`: the paper's)
  impl->prescribed_group.clear();
  try {
    for (std::size_t k = 0; k < a.size(); k += 2) {
      if (k + 1 >= a.size()) error->all(FLERR, "pair_style dustcake: keyword {} has no value", a[k]);
      const std::string &key = a[k], &val = a[k + 1];
      if (key == "model") nb::apply_preset(val, cfg);
      else if (const auto kind = nb::kind_of(key)) cfg[*kind] = val;
      else if (key == "twisting_modulus") cfg.pair_options.twisting_modulus = dc::contact::parse_twisting_modulus(val);
      else if (key == "rolling_critical") cfg.pair_options.rolling_critical = dc::contact::parse_rolling_critical(val);
      else if (key == "hertz_prefactor") cfg.pair_options.hertz_prefactor = dc::contact::parse_hertz_prefactor(val);
      else if (key == "damping_decay") cfg.damping_decay = utils::numeric(FLERR, val.c_str(), false, lmp);
      else if (key == "damping_periods") cfg.damping_periods = utils::numeric(FLERR, val.c_str(), false, lmp);
      else if (key == "prescribed") impl->prescribed_group = val;
      else
        error->all(FLERR,
                   "pair_style dustcake: unknown keyword {} (allowed: model normal damping rolling sliding "
                   "twisting asperity twisting_modulus rolling_critical hertz_prefactor damping_decay "
                   "damping_periods prescribed)",
                   key);
    }
    impl->cfg = cfg;
    impl->model = std::make_unique<nb::ContactModel>(cfg);
    impl->fns = nb::contact_functions(*impl->model);
  } catch (const std::exception &e) {
    error->all(FLERR, "pair_style dustcake: {}", e.what());
  }
  const nb::ContactModel &m = *impl->model;
  int nh = 0;
  for (const nb::SubModel *s :
       {static_cast<const nb::SubModel *>(&m.normal()), static_cast<const nb::SubModel *>(&m.damping()),
        static_cast<const nb::SubModel *>(&m.rolling()), static_cast<const nb::SubModel *>(&m.sliding()),
        static_cast<const nb::SubModel *>(&m.twisting()), static_cast<const nb::SubModel *>(&m.asperity())})
    nh = std::max(nh, s->history_offset() + s->history_size());
  impl->nh = nh;
  impl->dnum = H_SUB + nh;
  for (auto &c : impl->cache) c.clear();
}

/* ----------------------------------------------------------------------
   pair_coeff I I MATERIAL [asperity_epsilon EPS] [xi_crit XI]   (or * *): one material per type;
   MATERIAL is a dustcake built-in name or a .toml file. Unlike types mix by dustcake's own rules.
------------------------------------------------------------------------- */

void PairDustcake::coeff(int narg, char **arg)
{
  if (narg < 3) error->all(FLERR, "Incorrect args for pair coefficients: pair_coeff I I MATERIAL [keyword value ...]");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  if (!(ilo == jlo && ihi == jhi))
    error->all(FLERR,
               "pair_coeff {} {}: pair dustcake takes one material per type (pair_coeff I I MATERIAL, or * *); "
               "unlike types mix by dustcake's rules (contact::pair_properties)",
               arg[0], arg[1]);
  dc::Material mat;
  std::vector<std::string> args(arg + 2, arg + narg);
  try {
    mat = dc::find_material(arg[2]);
    for (int k = 3; k < narg; k += 2) {
      if (k + 1 >= narg) error->all(FLERR, "pair_coeff dustcake: keyword {} has no value", arg[k]);
      const std::string key = arg[k];
      const double val = utils::numeric(FLERR, arg[k + 1], false, lmp);
      if (key == "asperity_epsilon") mat.asperity_epsilon = val;
      else if (key == "xi_crit") mat.xi_crit = val;
      else error->all(FLERR, "pair_coeff dustcake: unknown keyword {} (allowed: asperity_epsilon xi_crit)", key);
    }
    mat.validate();
  } catch (const std::exception &e) {
    error->all(FLERR, "pair_coeff dustcake: {}", e.what());
  }
  for (int i = ilo; i <= ihi; i++) {
    impl->material[i] = mat;
    impl->coeff_args[i] = args;
    for (int j = std::max(jlo, i); j <= jhi; j++) setflag[i][j] = 1;
  }
  for (auto &c : impl->cache) c.clear();
}

/* ---------------------------------------------------------------------- */

void PairDustcake::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Pair dustcake requires atom attributes radius, rmass, omega, torque (atom_style sphere)");
  if (comm->ghost_velocity == 0) error->all(FLERR, "Pair dustcake requires ghost atoms store velocity (comm_modify vel yes)");
  if (strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "Pair dustcake requires units si (dustcake's internal units), not units {}", update->unit_style);
  if (!atom->tag_enable) error->all(FLERR, "Pair dustcake requires atom IDs");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Pair dustcake does not support run_style respa (use verlet)");
  if (!impl->model) apply_settings();

  int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;

  if (fix_history == nullptr) {
    fix_history = (FixNeighHistory *) modify->replace_fix(
        "NEIGH_HISTORY_DUSTCAKE_DUMMY", "NEIGH_HISTORY_DUSTCAKE all NEIGH_HISTORY " + std::to_string(impl->dnum), 1);
    fix_history->pair = this;
  } else {
    int ifix = modify->find_fix("NEIGH_HISTORY_DUSTCAKE");
    if (ifix < 0) error->all(FLERR, "Pair dustcake: could not find its fix NEIGH_HISTORY_DUSTCAKE");
    fix_history = (FixNeighHistory *) modify->fix[ifix];
  }
  {
    int ifix = modify->find_fix("DUSTCAKE_EVENTS");
    if (ifix < 0) error->all(FLERR, "Pair dustcake: its fix DUSTCAKE_EVENTS was deleted (unfix DUSTCAKE_EVENTS)");
    fix_events = (FixDustcakeEvents *) modify->fix[ifix];
    // After read_restart the fix was created (with this pair, while the restart file's force fields were
    // read) before the stored fix states were; re-creating it once, in place and under the same ID, hands it
    // its stored state (the cumulative tallies).
    if (!impl->events_restart_checked && modify->nfix_restart_global > 0)
      fix_events = (FixDustcakeEvents *) modify->add_fix("DUSTCAKE_EVENTS all DUSTCAKE_EVENTS", 1);  // same ID: in place
    impl->events_restart_checked = true;
    fix_events->pair = this;
  }

  impl->walls.clear();
  for (int k = 0; k < modify->nfix; k++) {
    auto *w = dynamic_cast<FixWallDustcake *>(modify->fix[k]);
    if (!w) continue;
    Impl::Wall W{w, dc::Material{}, std::vector<std::vector<Impl::Key>>(atom->ntypes + 1)};
    try {
      W.material = dc::find_material(w->material);
      W.material.validate();
    } catch (const std::exception &e) {
      error->all(FLERR, "fix wall/dustcake {}: {}", w->id, e.what());
    }
    impl->walls.push_back(std::move(W));
  }
  impl->prescribed_bit = 0;
  if (!impl->prescribed_group.empty()) {
    const int g = group->find(impl->prescribed_group);
    if (g < 0) error->all(FLERR, "pair_style dustcake: prescribed group {} does not exist", impl->prescribed_group);
    impl->prescribed_bit = group->bitmask[g];
  }

  // largest radius per type (sets the cutoffs), and the check that rmass is dustcake's sphere mass
  const int n = atom->ntypes;
  std::vector<double> onerad(n + 1, 0.0);
  double *radius = atom->radius, *rmass = atom->rmass;
  int *type = atom->type;
  int mismatch = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    onerad[type[i]] = std::max(onerad[type[i]], radius[i]);
    if (impl->material[type[i]]) {
      const double m = dc::contact::sphere_mass(radius[i], impl->material[type[i]]->density);
      if (std::abs(rmass[i] - m) > 1e-12 * m) mismatch = 1;
    }
  }
  MPI_Allreduce(onerad.data() + 1, impl->maxrad.data() + 1, n, MPI_DOUBLE, MPI_MAX, world);
  int anymismatch = 0;
  MPI_Allreduce(&mismatch, &anymismatch, 1, MPI_INT, MPI_MAX, world);
  if (anymismatch && comm->me == 0)
    error->warning(FLERR,
                   "pair dustcake: some atom masses differ from dustcake's sphere mass 4/3 pi r^3 rho of their "
                   "type's material (rmass is used in the event resolution, the material density in the "
                   "pair constants)");
  impl->maxrad_type_max = 0.0;
  for (int i = 1; i <= n; i++) impl->maxrad_type_max = std::max(impl->maxrad_type_max, impl->maxrad[i]);
  if (neighbor->every != 1 || neighbor->delay != 0 || neighbor->dist_check != 1)
    if (comm->me == 0)
      error->warning(FLERR, "pair dustcake: use neigh_modify delay 0 every 1 check yes (contacts form at touching)");
}

/* ---------------------------------------------------------------------- */

double PairDustcake::init_one(int i, int j)
{
  if (!impl->material[i] || !impl->material[j])
    error->all(FLERR, "pair dustcake: no material for type {} (pair_coeff {} {} MATERIAL)",
               impl->material[i] ? j : i, impl->material[i] ? j : i, impl->material[i] ? j : i);
  double ri = impl->maxrad[i], rj = impl->maxrad[j];
  if (!(ri > 0.0) || !(rj > 0.0)) ri = rj = impl->maxrad_type_max;
  if (!(ri > 0.0)) return 0.0;
  const double cut = radii2cut(ri, rj);
  // a contact kept down to -delta_c must stay in the neighbour list across a rebuild
  const double reach = cut - ri - rj;
  if (!(neighbor->skin > 1.5 * reach))
    error->all(FLERR,
               "pair dustcake: neighbor skin {} m is too small for types {} {}: contacts live down to {} m beyond "
               "touching; use a skin > {} m",
               neighbor->skin, i, j, reach, 1.5 * reach);
  return cut;
}

double PairDustcake::radii2cut(double r1, double r2)
{
  // reach beyond touching: the rupture overlap of the largest type pair (dustcake's normal model)
  double reach = 0.0;
  try {
    for (int ti = 1; ti <= impl->ntypes; ti++)
      for (int tj = ti; tj <= impl->ntypes; tj++) {
        if (!impl->material[ti] || !impl->material[tj]) continue;
        const int pt = impl->pair_type(ti, r1, tj, r2);
        reach = std::max(reach, -impl->model->normal().rupture_overlap(pt));
      }
  } catch (const std::exception &e) {
    error->all(FLERR, "pair dustcake: {}", e.what());
  }
  return r1 + r2 + reach;
}

double PairDustcake::atom2cut(int i)
{
  const double r = atom->radius[i];
  return radii2cut(r, r);
}

/* ---------------------------------------------------------------------- */

void PairDustcake::transfer_history(double *source, double *target)
{
  for (int k = 0; k < impl->dnum; k++) target[k] = source[k];
}

int PairDustcake::history_size() const { return impl->dnum; }

void PairDustcake::contact_tags(int groupbit, std::vector<tagint> &tags) const
{
  if (!list || !fix_history) error->all(FLERR, "compute dustcake/contacts: pair dustcake has no neighbour list yet (use it in a run)");
  const tagint *tag = atom->tag;
  const int *mask = atom->mask;
  int **firsttouch = fix_history->firstflag;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *touch = firsttouch[i];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (!touch[jj]) continue;
      const int j = jlist[jj] & NEIGHMASK;
      tags.push_back(std::min(tag[i], tag[j]));
      tags.push_back(std::max(tag[i], tag[j]));
    }
  }
}
int PairDustcake::tally_count() { return T_COUNT; }
double PairDustcake::tally(int k) const { return impl->tallies[k]; }
void PairDustcake::set_tally(int k, double value) { impl->tallies[k] = value; }

/* ---------------------------------------------------------------------- */

void PairDustcake::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  Impl &I = *impl;
  const nb::ContactModel &M = *I.model;
  const nb::NormalModel &nm = M.normal();
  const nb::DampingModel &damp = M.damping();
  const nb::TangentialModel &roll = M.rolling(), &slide = M.sliding(), &twist = M.twisting();
  const nb::AsperityModel &asp = M.asperity();

  const bool setup = update->setupflag != 0;
  // The set-up of a run resumed from a restart (fix dustcake/resume): the history stays as the restart holds it,
  // no contact forms (the restart's run forms them at its next step, with their events), no tally is booked; the
  // forces are evaluated for the set-up's output only (the fix puts the restart's forces back after it).
  const bool resume = setup && resume_setup;
  const double dt = update->dt, h = 0.5 * dt;
  const double skin = neighbor->skin;
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  double *radius = atom->radius, *rmass = atom->rmass;
  int *type = atom->type, *mask = atom->mask;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  const int dnum = I.dnum;
  const int pbit = I.prescribed_bit;
  auto invm = [&](int k) { return (mask[k] & pbit) ? 0.0 : 1.0 / rmass[k]; };
  auto invI = [&](int k) { return (mask[k] & pbit) ? 0.0 : 1.0 / (0.4 * rmass[k] * radius[k] * radius[k]); };
  auto mine = [&](int k) { return newton || k < nlocal; };    // apply to atom k on this rank

  const int inum = list->inum;
  int *ilist = list->ilist, *numneigh = list->numneigh, **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  auto geometry = [&](int a, int b, const Eigen::Vector3d &n, double d) {
    nb::ContactGeometry g;    // System::geometry for a sphere-sphere contact
    g.r1 = radius[a];
    g.x1 = vec(x[a]);
    g.w1 = vec(omega[a]);
    g.v1 = vec(v[a]);
    g.d = d;
    g.n = n;
    g.r2 = radius[b];
    g.w2 = vec(omega[b]);
    g.v2 = vec(v[b]);
    g.wall_point.setZero();
    return g;
  };
  auto wall_geometry = [&](int i, const Eigen::Vector3d &P, const Eigen::Vector3d &Nw, const Eigen::Vector3d &Vw) {
    nb::ContactGeometry g;    // System::geometry for a flat-wall contact
    g.r1 = radius[i];
    g.x1 = vec(x[i]);
    g.w1 = vec(omega[i]);
    g.v1 = vec(v[i]);
    g.flat = true;
    g.r2 = kInf;
    g.n = -Nw;
    g.wall_point = P;
    g.d = (vec(x[i]) - P).dot(Nw);
    g.w2.setZero();
    g.v2 = Vw;
    return g;
  };

  try {
    // ---------------------------------------------------------------- pass A: pointers, events
    bool any = false;
    I.live.clear();
    // (at set-up too: a flat-wall contact's pointer is turned in its set-up pass A)
    I.step_rotations(omega, nlocal + atom->nghost, dt);
    // nb::turn_pointer(p, omega[k], dt), the same bits, for the pointer p[0..2] as stored (read from the history
    // itself: a copy just written would stall the load)
    auto turned = [&](const double *p, int k) {
      return nb::fm::eig(nb::fm::turn(I.rot_c[k], I.rot_q[k], nb::fm::V3<double>{p[0], p[1], p[2]}));
    };
    if (!setup) fix_events->forward_vsync();
    double **vsync = fix_events->vsync, **dvw = fix_events->dvw, **acc = fix_events->acc;
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      int *touch = firsttouch[i];
      double *allhist = firsthistory[i];
      int *jlist = firstneigh[i];
      const int jnum = numneigh[i];
      for (int jj = 0; jj < jnum; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        int a = i, b = j;
        if (tag[j] < tag[i]) std::swap(a, b);
        double *hh = &allhist[dnum * jj];
        // distance and normal as the engine's contact pass computes them (fm::normal_of, inline)
        double d;
        nb::fm::V3<double> nv;
        nb::fm::normal_of(nb::fm::V3<double>{x[b][0] - x[a][0], x[b][1] - x[a][1], x[b][2] - x[a][2]}, d, nv);
        const Eigen::Vector3d n = nb::fm::eig(nv);
        const bool count = newton || a < nlocal;
        if (touch[jj]) {
          const int pt = I.pair_type(type[a], radius[a], type[b], radius[b]);
          if (setup) {
            I.live.push_back({i, j, a, b, pt, hh, d, n, count});
            continue;
          }
          nb::ContactState s;
          I.load(hh, s);
          s.n1 = turned(hh + H_N1, a);
          s.n2 = turned(hh + H_N2, b);
          const nb::ContactGeometry g = geometry(a, b, n, d);
          I.fns.advance(M, g, s, dt);
          I.store(hh, s);
          const double rupt = nm.rupture_overlap(pt);
          const double beyond = (radius[a] + radius[b] - d) - rupt;
          if (!(beyond < 0.0)) {
            I.live.push_back({i, j, a, b, pt, hh, d, n, count});
            continue;
          }
          const double ima = invm(a), imb = invm(b);
          const double invsum = ima + imb;
          const double u = (vec(vsync[b]) - vec(vsync[a])).dot(n);
          const double mu = invsum > 0.0 ? 1.0 / invsum : kInf;
          const double E = (invsum > 0.0 ? 0.5 * mu * u * u : 0.0) + I.normal_energy(pt, hh[H_DELTA]);
          const double U_r = nm.energy(pt, rupt);
          if (invsum > 0.0 && E < U_r && beyond > -0.25 * skin) {
            I.live.push_back({i, j, a, b, pt, hh, d, n, count});
            continue;
          }
          // rupture (System::detect_events)
          if (count) {
            I.tallies[T_BREAKING] += U_r;
            I.tallies[T_ROLLING] += hh[H_UR];
            I.tallies[T_SLIDING] += hh[H_US];
            I.tallies[T_TWISTING] += hh[H_UT];
            I.tallies[T_RUPTURES] += 1.0;
          }
          const Eigen::Vector3d Ft = vec(hh + H_FT), M1 = vec(hh + H_M1), M2 = vec(hh + H_M2);
          if (mine(a)) {
            const Eigen::Vector3d dva = -((h * ima) * Ft), dwa = -((h * invI(a)) * M1);
            for (int k = 0; k < 3; k++) {
              dvw[a][k] += dva[k];
              dvw[a][3 + k] += dwa[k];
            }
          }
          if (mine(b)) {
            const Eigen::Vector3d dvb = (h * imb) * Ft, dwb = -((h * invI(b)) * M2);
            for (int k = 0; k < 3; k++) {
              dvw[b][k] += dvb[k];
              dvw[b][3 + k] += dwb[k];
            }
          }
          any = true;
          if (mine(a)) acc[a][2] += 1.0;
          if (mine(b)) acc[b][2] += 1.0;
          if (invsum > 0.0) I.pending.push_back({false, a, b, n, u, E - U_r, hh[H_FN], mu, nullptr, count});
          touch[jj] = 0;
          for (int k = 0; k < dnum; k++) hh[k] = 0.0;
        } else {
          if (resume) continue;
          const double delta = radius[a] + radius[b] - d;
          if (delta < -skin) continue;
          const int pt = I.pair_type(type[a], radius[a], type[b], radius[b]);
          // At set-up, listed contacts (contacts FILE) form down to the rupture overlap: System forms the
          // aggregate's listed contacts whatever their overlap, stretched ones included.
          const bool listed = setup && !I.listed.empty() && delta >= nm.rupture_overlap(pt) &&
              I.listed.count({std::min<long>(tag[a], tag[b]), std::max<long>(tag[a], tag[b])}) > 0;
          if (delta < nm.onset_overlap(pt) && !listed) continue;
          // formation (System::form_contact; at set-up without an event, as System::finalize_setup)
          nb::ContactState s;
          s.n1 = n;
          s.n2 = -n;
          M.init_contact(s);
          for (int k = 0; k < dnum; k++) hh[k] = 0.0;
          I.store(hh, s);
          hh[H_DELTA] = delta;
          touch[jj] = 1;
          I.live.push_back({i, j, a, b, pt, hh, d, n, count});
          if (setup) continue;
          const double U_touch = nm.energy(pt, nm.onset_overlap(pt));
          if (count) {
            I.tallies[T_ONSET] -= U_touch;
            I.tallies[T_ONSETS] += 1.0;
          }
          if (mine(a)) acc[a][1] += 1.0;
          if (mine(b)) acc[b][1] += 1.0;
          const double invsum = invm(a) + invm(b);
          if (!(invsum > 0.0)) continue;
          const double mu = 1.0 / invsum;
          const double u = (vec(vsync[b]) - vec(vsync[a])).dot(n);
          const double E_kin = 0.5 * mu * u * u;
          double E_asp = 0.0;
          if (asp.active() && u < 0.0) {
            E_asp = std::min(asp.energy(pt, E_kin), E_kin);
            if (count) I.tallies[T_ASPERITY] += E_asp;
          }
          I.pending.push_back(
              {true, a, b, n, u, E_kin - E_asp + U_touch - I.normal_energy(pt, delta), 0.0, mu, hh, count});
        }
      }
    }
    // ---------------------------------------------------------------- pass A, flat walls (fix wall/dustcake)
    for (auto &W : I.walls) {
      FixWallDustcake &fw = *W.fix;
      double pw[3];
      fw.point(pw);
      const Eigen::Vector3d P = vec(pw), Nw = vec(fw.normal), Vw = vec(fw.velocity);
      for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & fw.groupbit)) continue;
        double *st = fw.state[i], *hh = st + 4;
        const int pt = I.wall_pair_type(W, type[i], radius[i]);
        const double dist = (vec(x[i]) - P).dot(Nw);
        const Eigen::Vector3d n = -Nw;
        if (st[0] != 0.0) {
          nb::ContactState s;
          I.load(hh, s);
          s.anchor = vec(st + 1);
          s.n1 = turned(hh + H_N1, i);
          const nb::ContactGeometry g = wall_geometry(i, P, Nw, Vw);
          I.fns.advance(M, g, s, dt);
          I.store(hh, s);
          put(st + 1, s.anchor);
          const double rupt = nm.rupture_overlap(pt);
          const double beyond = (radius[i] - dist) - rupt;
          if (!(beyond < 0.0)) continue;
          const double invsum = invm(i);
          const double u = (Vw - vec(vsync[i])).dot(n);
          const double mu = invsum > 0.0 ? 1.0 / invsum : kInf;
          const double E = (invsum > 0.0 ? 0.5 * mu * u * u : 0.0) + I.normal_energy(pt, hh[H_DELTA]);
          const double U_r = nm.energy(pt, rupt);
          if (invsum > 0.0 && E < U_r && beyond > -0.25 * skin) continue;
          I.tallies[T_BREAKING] += U_r;
          I.tallies[T_ROLLING] += hh[H_UR];
          I.tallies[T_SLIDING] += hh[H_US];
          I.tallies[T_TWISTING] += hh[H_UT];
          I.tallies[T_RUPTURES] += 1.0;
          const Eigen::Vector3d dv = -((h * invsum) * vec(hh + H_FT)), dw = -((h * invI(i)) * vec(hh + H_M1));
          for (int k = 0; k < 3; k++) {
            dvw[i][k] += dv[k];
            dvw[i][3 + k] += dw[k];
          }
          any = true;
          acc[i][2] += 1.0;
          if (invsum > 0.0) I.pending.push_back({false, i, -1, n, u, E - U_r, hh[H_FN], mu, nullptr, true});
          for (int k = 0; k < fw.dnum; k++) st[k] = 0.0;
        } else {
          if (resume) continue;
          const double delta = radius[i] - dist;
          if (delta < -skin) continue;
          if (delta < nm.onset_overlap(pt)) continue;
          nb::ContactState s;
          s.n1 = n;
          s.n2 = -n;
          s.anchor = vec(x[i]) + radius[i] * n - P;
          M.init_contact(s);
          for (int k = 0; k < fw.dnum; k++) st[k] = 0.0;
          I.store(hh, s);
          put(st + 1, s.anchor);
          hh[H_DELTA] = delta;
          st[0] = 1.0;
          if (setup) continue;
          const double U_touch = nm.energy(pt, nm.onset_overlap(pt));
          I.tallies[T_ONSET] -= U_touch;
          I.tallies[T_ONSETS] += 1.0;
          acc[i][1] += 1.0;
          const double invsum = invm(i);
          if (!(invsum > 0.0)) continue;
          const double mu = 1.0 / invsum;
          const double u = (Vw - vec(vsync[i])).dot(n);
          const double E_kin = 0.5 * mu * u * u;
          double E_asp = 0.0;
          if (asp.active() && u < 0.0) {
            E_asp = std::min(asp.energy(pt, E_kin), E_kin);
            I.tallies[T_ASPERITY] += E_asp;
          }
          I.pending.push_back(
              {true, i, -1, n, u, E_kin - E_asp + U_touch - I.normal_energy(pt, delta), 0.0, mu, hh, true});
        }
      }
    }
    // ---------------------------------------------------------------- pass B: take-backs onto v, omega
    if (!setup) fix_events->apply_increments(any, true);

    // ---------------------------------------------------------------- pass C: forces
    std::vector<double> scratch;
    double elastic[kElastic] = {0.0, 0.0, 0.0, 0.0};
    double ncontacts = 0.0;
    const double dt_weight = setup ? 0.0 : dt;
    for (const Impl::Live &c : I.live) {
      {
        const int i = c.i, j = c.j, a = c.a, b = c.b, pt = c.pt;
        const bool count = c.count;
        double *hh = c.hh;
        nb::ContactGeometry g = geometry(a, b, c.n, c.d);
        nb::ContactState s;
        I.load(hh, s);
        if (resume) {    // evaluated on a copy: the history stays the restart's
          scratch.assign(hh, hh + dnum);
          hh = scratch.data();
        }
        const Impl::Forces cf = I.contact_forces(pt, g, s, hh);
        const Eigen::Vector3d &F1 = cf.F1;
        const nb::TangentialResult &t = cf.t;
        const double delta = cf.delta;
        if (mine(a)) {
          for (int k = 0; k < 3; k++) {
            f[a][k] += F1[k];
            torque[a][k] += t.M1[k];
          }
          acc[a][0] += 1.0;
        }
        if (mine(b)) {
          for (int k = 0; k < 3; k++) {
            f[b][k] -= F1[k];
            torque[b][k] += t.M2[k];
          }
          acc[b][0] += 1.0;
        }
        if (count) {
          if (!resume) {
            I.tallies[T_ROLLING] += cf.d_roll;
            I.tallies[T_SLIDING] += cf.d_slide;
            I.tallies[T_TWISTING] += cf.d_twist;
            I.tallies[T_DAMPING] += cf.p_damp * dt_weight;
          }
          ncontacts += 1.0;
        }
        if (evflag) {
          // Energy of this contact, on energy steps only (the virial of every step does not need it, and the
          // normal energy solves a(delta) from scratch): the engine's Energies (normal_energy + the three springs).
          double U = 0.0;
          if (eflag) {
            const double U_n = I.normal_energy(pt, delta);
            const double U_r = roll.energy(pt, g, s), U_s = slide.energy(pt, g, s), U_t = twist.energy(pt, g, s);
            if (count) {
              elastic[0] += U_n;
              elastic[1] += U_r;
              elastic[2] += U_s;
              elastic[3] += U_t;
            }
            U = U_n + U_r + U_s + U_t;
          }
          const double sgn = (a == i) ? 1.0 : -1.0;    // force on i, separation x_i - x_j
          ev_tally_xyz(i, j, nlocal, newton, U, 0.0, sgn * F1[0], sgn * F1[1], sgn * F1[2], x[i][0] - x[j][0],
                       x[i][1] - x[j][1], x[i][2] - x[j][2]);
        }
      }
    }
    // ---------------------------------------------------------------- pass C, flat walls
    for (auto &W : I.walls) {
      FixWallDustcake &fw = *W.fix;
      double pw[3];
      fw.point(pw);
      const Eigen::Vector3d P = vec(pw), Nw = vec(fw.normal), Vw = vec(fw.velocity);
      Eigen::Vector3d Fwall = Eigen::Vector3d::Zero();
      for (int i = 0; i < nlocal; i++) {
        double *st = fw.state[i], *hh = st + 4;
        if (st[0] == 0.0) continue;
        if (resume) {    // evaluated on a copy: the wall contact's state stays the restart's
          scratch.assign(st, st + fw.dnum);
          st = scratch.data();
          hh = st + 4;
        }
        const int pt = I.wall_pair_type(W, type[i], radius[i]);
        nb::ContactGeometry g = wall_geometry(i, P, Nw, Vw);
        nb::ContactState s;
        I.load(hh, s);
        s.anchor = vec(st + 1);
        const Impl::Forces cf = I.contact_forces(pt, g, s, hh);
        put(st + 1, s.anchor);
        for (int k = 0; k < 3; k++) {
          f[i][k] += cf.F1[k];
          torque[i][k] += cf.t.M1[k];
        }
        Fwall -= cf.F1;
        acc[i][0] += 1.0;
        if (!resume) {
          I.tallies[T_ROLLING] += cf.d_roll;
          I.tallies[T_SLIDING] += cf.d_slide;
          I.tallies[T_TWISTING] += cf.d_twist;
          I.tallies[T_DAMPING] += cf.p_damp * dt_weight;
        }
        ncontacts += 1.0;
        if (eflag) {
          const double U_n = I.normal_energy(pt, cf.delta);
          const double U_r = roll.energy(pt, g, s), U_s = slide.energy(pt, g, s), U_t = twist.energy(pt, g, s);
          elastic[0] += U_n;
          elastic[1] += U_r;
          elastic[2] += U_s;
          elastic[3] += U_t;
          if (eflag_global) eng_vdwl += U_n + U_r + U_s + U_t;
          if (eflag_atom) eatom[i] += U_n + U_r + U_s + U_t;
        }
      }
      put(fw.wall_force, Fwall);
    }
    fix_events->finish_counts();
    if (setup) I.listed.clear();    // the listed contacts are the initial state of the first run only
    if (setup) resume_setup = false;
    for (int k = 0; k < kElastic; k++) pvector[k] = elastic[k];
    for (int k = 0; k < T_COUNT; k++) pvector[kElastic + k] = I.tallies[k];
    pvector[kElastic + T_COUNT] = ncontacts;
  } catch (const std::exception &e) {
    error->one(FLERR, "pair dustcake: {}", e.what());
  }
}

/* ----------------------------------------------------------------------
   System::apply_event_corrections: a momentum-conserving normal impulse per event gives the pair the
   relative normal kinetic energy it would have had if the force jump had happened at the threshold.
------------------------------------------------------------------------- */

void PairDustcake::end_of_step_events()
{
  Impl &I = *impl;
  const double dt = update->dt;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  const int pbit = I.prescribed_bit;
  double **dvw = fix_events->dvw;
  auto invm = [&](int k) { return (mask[k] & pbit) ? 0.0 : 1.0 / rmass[k]; };
  const bool any = !I.pending.empty();
  for (const auto &e : I.pending) {
    const double fn_new = e.onset ? e.hist[H_FN] : 0.0;
    const double u_pair_only = e.u + 0.5 * dt * (e.fn_old + fn_new) / e.mu;
    double u_target = 0.0;
    if (e.K < 0.0) {
      if (e.count) {
        I.tallies[T_EVENT] += e.K;
        I.tallies[T_CLAMPED] += 1.0;
      }
    } else {
      const double sign = e.onset ? (e.u <= 0.0 ? -1.0 : 1.0) : (e.u >= 0.0 ? 1.0 : -1.0);
      u_target = sign * std::sqrt(2.0 * e.K / e.mu);
    }
    const double J = e.mu * (u_target - u_pair_only);
    if (newton || e.a < nlocal) {
      const Eigen::Vector3d dv = -((J * invm(e.a)) * e.n);
      for (int k = 0; k < 3; k++) dvw[e.a][k] += dv[k];
    }
    if (e.b >= 0 && (newton || e.b < nlocal)) {
      const Eigen::Vector3d dv = (J * invm(e.b)) * e.n;
      for (int k = 0; k < 3; k++) dvw[e.b][k] += dv[k];
    }
  }
  I.pending.clear();
  fix_events->apply_increments(any, false);
}

/* ----------------------------------------------------------------------
   restarts: the pair_style and pair_coeff arguments as text; the contact history is NEIGH_HISTORY's
------------------------------------------------------------------------- */

void PairDustcake::write_restart(FILE *fp)
{
  std::ostringstream os;
  os << impl->settings_args.size();
  for (const auto &s : impl->settings_args) os << ' ' << s.size() << ':' << s;
  for (int i = 1; i <= atom->ntypes; i++) {
    os << ' ' << impl->coeff_args[i].size();
    for (const auto &s : impl->coeff_args[i]) os << ' ' << s.size() << ':' << s;
  }
  const std::string text = os.str();
  const long n = static_cast<long>(text.size());
  fwrite(&n, sizeof(long), 1, fp);
  fwrite(text.data(), 1, text.size(), fp);
}

void PairDustcake::read_restart(FILE *fp)
{
  long n = 0;
  if (comm->me == 0) utils::sfread(FLERR, &n, sizeof(long), 1, fp, nullptr, error);
  MPI_Bcast(&n, 1, MPI_LONG, 0, world);
  std::string text(n, '\0');
  if (comm->me == 0) utils::sfread(FLERR, &text[0], 1, n, fp, nullptr, error);
  MPI_Bcast(&text[0], static_cast<int>(n), MPI_CHAR, 0, world);
  std::istringstream is(text);
  auto read_list = [&is]() {
    std::size_t count = 0;
    is >> count;
    std::vector<std::string> out;
    for (std::size_t k = 0; k < count; k++) {
      std::size_t len = 0;
      char colon = 0;
      is >> len >> colon;
      std::string s(len, '\0');
      is.read(&s[0], static_cast<std::streamsize>(len));
      out.push_back(s);
    }
    return out;
  };
  impl->settings_args = read_list();
  apply_settings();
  allocate();
  for (int i = 1; i <= atom->ntypes; i++) {
    auto args = read_list();
    if (args.empty()) continue;
    std::vector<std::string> full = {std::to_string(i), std::to_string(i)};
    full.insert(full.end(), args.begin(), args.end());
    std::vector<char *> argv;
    for (auto &s : full) argv.push_back(&s[0]);
    coeff(static_cast<int>(argv.size()), argv.data());
  }
}

double PairDustcake::memory_usage()
{
  double bytes = Pair::memory_usage();
  bytes += static_cast<double>(impl->pending.capacity() * sizeof(Impl::Event));
  return bytes;
}
