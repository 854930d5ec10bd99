// THE sub-model registry of the N-body engine: one row per (keyword, kind).
//
// To add a sub-model (docs/engine.md, "Adding a sub-model"):
//   1. derive from the kind's base class in submodel.hpp (NormalModel, DampingModel, TangentialModel,
//      AsperityModel) in models.hpp/.cpp (or its own file), implementing precompute() from
//      contact::PairProperties -- call the closed-form functions of lib/dustcake/contact, never re-derive them;
//   2. declare its per-contact history with history_size() (at most kMaxHistory doubles in all);
//   3. add one row below; the CLI options (--normal, --damping, ...) and `dustcake collide --list-models`
//      pick it up from this table;
//   4. add a test in tests/nbody/ and a line to the table in docs/engine.md.
#include "dustcake/nbody/registry.hpp"

#include "dustcake/core/error.hpp"
#include "dustcake/nbody/kernels.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/models_lammps.hpp"

namespace dustcake::nbody {

std::string_view to_string(Kind k) {
  switch (k) {
    case Kind::normal: return "normal";
    case Kind::damping: return "damping";
    case Kind::rolling: return "rolling";
    case Kind::sliding: return "sliding";
    case Kind::twisting: return "twisting";
    case Kind::asperity: return "asperity";
  }
  return "?";
}

namespace {
template <class T>
std::unique_ptr<SubModel> make(const ModelConfig&) {
  return std::make_unique<T>();
}
}  // namespace

const std::vector<RegistryEntry>& registry() {
  static const std::vector<RegistryEntry> table = {
      // keyword         kind              creator
      {"jkr", Kind::normal, &make<NormalJkr>,
       "JKR with hysteresis: forms at delta = 0, breaks at -delta_c (PD08 eqs. 4.13-4.16)"},
      {"jkr/lammps-2021", Kind::normal, &make<NormalJkrLammps>,
       "LAMMPS 2021 granular jkr: same curve, forms at delta > 0 (strict), breaks at -delta_p = -a_p^2/(3R)"},
      {"none", Kind::damping, &make<DampingNone>, "no normal damping"},
      {"pd08", Kind::damping,
       [](const ModelConfig& c) -> std::unique_ptr<SubModel> {
         return std::make_unique<DampingPd08>(c.damping_decay, c.damping_periods);
       },
       "weak damping F = c v_n, 95 % of the vibration energy in 100 periods (PD08 eq. 4.11)"},
      {"viscoelastic", Kind::damping, &make<DampingViscoelastic>,
       "F = (2 T_vis E*/nu^2) a d delta/dt (Krijt et al. 2013, as in DustSimulation)"},
      {"wada", Kind::rolling, &make<RollingWada>, "rolling spring k_r = 4 Fc/R, limit xi_crit (Wada et al. 2007)"},
      {"none", Kind::rolling,
       [](const ModelConfig&) -> std::unique_ptr<SubModel> { return std::make_unique<TangentialNone>(Kind::rolling); },
       "free rolling"},
      {"sds", Kind::rolling, &make<RollingSds>,
       "LAMMPS 2021 rolling sds: k_roll = k_r, pseudo-force capped at mu_roll |F_ne + 2 Fc|, lever R_eff"},
      {"wada", Kind::sliding, &make<SlidingWada>,
       "sliding spring k_s = 8 G* a0, limit (2-nu) a0/(16 pi) (Wada et al. 2007)"},
      {"none", Kind::sliding,
       [](const ModelConfig&) -> std::unique_ptr<SubModel> { return std::make_unique<TangentialNone>(Kind::sliding); },
       "free sliding"},
      {"linear_history", Kind::sliding, &make<SlidingLinearHistory>,
       "LAMMPS 2021 tangential linear_history: k_t = k_s, x_gamma_t = 0, capped at mu_s |F_ne + 2 Fc|"},
      {"wada", Kind::twisting, &make<TwistingWada>,
       "twisting spring k_t = (16/3) G_t a0^3, limit 1/(16 pi) (Wada et al. 2007)"},
      {"none", Kind::twisting,
       [](const ModelConfig&) -> std::unique_ptr<SubModel> { return std::make_unique<TangentialNone>(Kind::twisting); },
       "free twisting"},
      {"sds", Kind::twisting, &make<TwistingSds>,
       "LAMMPS 2021 twisting sds: k_twist = k_t (Wada), torque capped at mu_twist |F_ne + 2 Fc|"},
      {"pd08", Kind::asperity, &make<AsperityPd08>,
       "plastic asperities: E_asp = eps pi a_max^2 removed at first contact (PD08 eqs. 4.7-4.10)"},
      {"none", Kind::asperity, &make<AsperityNone>, "no asperity dissipation"},
  };
  return table;
}

std::string keywords_of(Kind kind) {
  std::string s;
  for (const auto& e : registry())
    if (e.kind == kind) s += (s.empty() ? "" : "|") + e.keyword;
  return s;
}

std::unique_ptr<SubModel> create_submodel(Kind kind, const std::string& keyword, const ModelConfig& cfg) {
  for (const auto& e : registry())
    if (e.kind == kind && e.keyword == keyword) return e.create(cfg);
  throw InputError(std::string(to_string(kind)) + " sub-model", "\"" + keyword + "\"", keywords_of(kind));
}

const std::vector<ModelPreset>& model_presets() {
  static const std::vector<ModelPreset> table = {
      {"default", "dustcake's Dominik-Tielens/Wada/PD08 set",
       "jkr", "none", "wada", "wada", "wada", "none"},
      {"lammps-2021",
       "the deck `dustcake lammps export` writes for LAMMPS 29 Sep 2021 (damping velocity = pd08, x_gamma_t = 0)",
       "jkr/lammps-2021", "pd08", "sds", "linear_history", "sds", "none"},
  };
  return table;
}

void apply_preset(const std::string& name, ModelConfig& cfg) {
  std::string names;
  for (const auto& p : model_presets()) {
    if (p.name == name) {
      cfg.normal = p.normal;
      cfg.damping = p.damping;
      cfg.rolling = p.rolling;
      cfg.sliding = p.sliding;
      cfg.twisting = p.twisting;
      cfg.asperity = p.asperity;
      return;
    }
    names += (names.empty() ? "" : "|") + p.name;
  }
  throw InputError("--model", "\"" + name + "\"", names);
}

ModelConfig ModelConfig::normal_only() {
  ModelConfig c;
  c.damping = "none";
  c.rolling = c.sliding = c.twisting = "none";
  c.asperity = "none";
  return c;
}

namespace {
template <class Base>
std::unique_ptr<Base> create_as(Kind kind, const std::string& kw, const ModelConfig& cfg) {
  auto p = create_submodel(kind, kw, cfg);
  auto* b = dynamic_cast<Base*>(p.get());
  if (!b || p->kind() != kind) throw Error("registry: row (" + kw + ", " + std::string(to_string(kind)) + ") is miswired");
  p.release();
  return std::unique_ptr<Base>(b);
}
}  // namespace

ContactModel::ContactModel(const ModelConfig& cfg) : m_cfg(cfg) {
  m_normal = create_as<NormalModel>(Kind::normal, cfg.normal, cfg);
  m_damping = create_as<DampingModel>(Kind::damping, cfg.damping, cfg);
  m_rolling = create_as<TangentialModel>(Kind::rolling, cfg.rolling, cfg);
  m_sliding = create_as<TangentialModel>(Kind::sliding, cfg.sliding, cfg);
  m_twisting = create_as<TangentialModel>(Kind::twisting, cfg.twisting, cfg);
  m_asperity = create_as<AsperityModel>(Kind::asperity, cfg.asperity, cfg);
  // History offsets in this order; the normal model's (a solver's warm start, not physics) comes last, so the
  // tangential histories keep the offsets that checkpoints written without it have.
  int off = 0;
  for (SubModel* s : {static_cast<SubModel*>(m_damping.get()), static_cast<SubModel*>(m_rolling.get()),
                      static_cast<SubModel*>(m_sliding.get()), static_cast<SubModel*>(m_twisting.get()),
                      static_cast<SubModel*>(m_asperity.get()), static_cast<SubModel*>(m_normal.get())}) {
    s->set_history_offset(off);
    off += s->history_size();
  }
  m_history_size = off;
  if (off > kMaxHistory) throw Error("contact model: sub-models need " + std::to_string(off) + " history doubles (max " +
                                     std::to_string(kMaxHistory) + ")");
}

int ContactModel::add_pair_type(const contact::PairProperties& p) {
  const int pt = static_cast<int>(m_pairs.size());
  m_normal->precompute(pt, p);
  m_damping->precompute(pt, p);
  m_rolling->precompute(pt, p);
  m_sliding->precompute(pt, p);
  m_twisting->precompute(pt, p);
  m_asperity->precompute(pt, p);
  m_pairs.push_back(p);
  return pt;
}

void ContactModel::init_contact(ContactState& s) const {
  s.hist.fill(0.0);
  m_normal->init_contact(s);
  m_damping->init_contact(s);
  m_rolling->init_contact(s);
  m_sliding->init_contact(s);
  m_twisting->init_contact(s);
  m_asperity->init_contact(s);
}

// ------------------------------------------------------------------------------------------- force kernels
// Sub-model combinations with a specialised (devirtualised) force kernel in the engine (kernels.hpp); every
// other combination runs the generic path, which computes the same numbers.
namespace {
struct KernelRow {
  const char *normal, *damping, *rolling, *sliding, *twisting;
  ForceKernel kernel;
};
constexpr KernelRow kKernels[] = {
    {"jkr", "none", "wada", "wada", "wada", ForceKernel::jkr_wada},
    {"jkr", "pd08", "wada", "wada", "wada", ForceKernel::jkr_pd08_wada},
    {"jkr/lammps-2021", "pd08", "sds", "linear_history", "sds", ForceKernel::lammps_2021},
};
}  // namespace

ForceKernel force_kernel(const ModelConfig& c) {
  for (const auto& r : kKernels)
    if (c.normal == r.normal && c.damping == r.damping && c.rolling == r.rolling && c.sliding == r.sliding &&
        c.twisting == r.twisting)
      return r.kernel;
  return ForceKernel::generic;
}

std::string_view to_string(ForceKernel k) {
  switch (k) {
    case ForceKernel::generic: return "generic";
    case ForceKernel::jkr_wada: return "jkr+wada";
    case ForceKernel::jkr_pd08_wada: return "jkr+pd08+wada";
    case ForceKernel::lammps_2021: return "lammps-2021";
  }
  return "?";
}

std::string ContactModel::describe() const {
  return "normal=" + m_cfg.normal + " damping=" + m_cfg.damping + " rolling=" + m_cfg.rolling +
         " sliding=" + m_cfg.sliding + " twisting=" + m_cfg.twisting + " asperity=" + m_cfg.asperity;
}

}  // namespace dustcake::nbody
