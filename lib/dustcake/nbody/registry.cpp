// THE sub-model registry of the N-body engine: one row per (keyword, kind).
//
// To add a sub-model (docs/engine.md, "Adding a sub-model"):
//   1. derive from the kind's base class in submodel.hpp (NormalModel, DampingModel, TangentialModel,
//      AsperityModel) in models.hpp/.cpp (or its own file), implementing precompute() from
//      contact::PairProperties -- call the closed-form functions of lib/dustcake/contact, never re-derive them;
//   2. declare its per-contact history with history_size() (at most kMaxHistory doubles in all);
//   3. add one row below, with its LAMMPS form (same / substituted by an engine keyword / none) and, for normal
//      and asperity models, the closed-form sticking threshold it implies; the CLI options (--normal,
//      --damping, ...), `dustcake collide --list-models`, the LAMMPS engine's model mapping and the predicted
//      v_crit pick it up from this table;
//   4. add a test in tests/nbody/ and a line to the table in docs/engine.md.
#include "dustcake/nbody/registry.hpp"

#include "dustcake/contact/sticking.hpp"
#include "dustcake/core/error.hpp"
#include "dustcake/nbody/kernels.hpp"
#include "dustcake/core/keywords.hpp"
#include "dustcake/core/material.hpp"
#include "dustcake/nbody/models.hpp"
#include "dustcake/nbody/models_lammps.hpp"

namespace dustcake::nbody {

namespace {
constexpr std::array<Keyword<Kind>, kKinds.size()> kKindNames{{{Kind::normal, "normal"},
                                                               {Kind::damping, "damping"},
                                                               {Kind::rolling, "rolling"},
                                                               {Kind::sliding, "sliding"},
                                                               {Kind::twisting, "twisting"},
                                                               {Kind::asperity, "asperity"}}};
}  // namespace

std::string_view to_string(Kind k) { return keyword_of(kKindNames, k); }

std::optional<Kind> kind_of(std::string_view name) {
  for (const auto& k : kKindNames)
    if (k.name == name) return k.value;
  return std::nullopt;
}

namespace {
template <class T>
std::unique_ptr<SubModel> make(const ModelConfig&) {
  return std::make_unique<T>();
}

using Form = LammpsForm;
using St = LammpsForm::Status;

Form same(const std::string& kw) { return {St::same, kw, ""}; }
Form substituted(const std::string& kw, const std::string& note) { return {St::substituted, kw, note}; }
Form none(const std::string& why) { return {St::none, "", why}; }

std::unique_ptr<SubModel> free_tangential(Kind k) { return std::make_unique<TangentialNone>(k); }

const std::string kLoadCaps = "LAMMPS caps the spring at mu |F_ne + 2 Fc| (load dependent; equal to Wada's limit at zero load)";

double cycle_jkr(const contact::PairProperties& p) { return p.E_cycle; }
double cycle_load_controlled(const contact::PairProperties& p) { return contact::cycle_energy_load_controlled(p.jkr); }
}  // namespace

const std::vector<RegistryEntry>& registry() {
  static const std::vector<RegistryEntry> table = {
      // keyword         kind              creator
      {"jkr", Kind::normal, &make<NormalJkr>,
       "JKR with hysteresis: forms at delta = 0, breaks at -delta_c (PD08 eqs. 4.13-4.16)",
       substituted("jkr/lammps-2021", "LAMMPS forms a contact only at r < R_i + R_j and breaks it at delta_p = "
                                      "a_p^2/(3R) (load-controlled pull-off), not at -delta_c"),
       &cycle_jkr, {}},
      {"jkr/lammps-2021", Kind::normal, &make<NormalJkrLammps>,
       "LAMMPS 2021 granular jkr: same curve, forms at delta > 0 (strict), breaks at -delta_p = -a_p^2/(3R)",
       same("jkr/lammps-2021"), &cycle_load_controlled, {}},
      {"none", Kind::damping, &make<DampingNone>, "no normal damping", same("none"), {}, {}},
      {"pd08", Kind::damping,
       [](const ModelConfig& c) -> std::unique_ptr<SubModel> {
         return std::make_unique<DampingPd08>(c.damping_decay, c.damping_periods);
       },
       "weak damping F = c v_n, 95 % of the vibration energy in 100 periods (PD08 eq. 4.11)",
       same("pd08"), {}, {}},
      {"viscoelastic", Kind::damping, &make<DampingViscoelastic>,
       "F = (2 T_vis E*/nu^2) a d delta/dt (Krijt et al. 2013, as in DustSimulation)", same("viscoelastic"), {}, {}},
      {"wada", Kind::rolling, &make<RollingWada>, "rolling spring k_r = 4 Fc/R, limit xi_crit (Wada et al. 2007)",
       substituted("sds", kLoadCaps), {}, {}},
      {"none", Kind::rolling, [](const ModelConfig&) { return free_tangential(Kind::rolling); }, "free rolling",
       none("the decks always write rolling sds"), {}, {}},
      {"sds", Kind::rolling, &make<RollingSds>,
       "LAMMPS 2021 rolling sds: k_roll = k_r, pseudo-force capped at mu_roll |F_ne + 2 Fc|, lever R_eff", same("sds"),
       {}, {}},
      {"wada", Kind::sliding, &make<SlidingWada>,
       "sliding spring k_s = 8 G* a0, limit (2-nu) a0/(16 pi) (Wada et al. 2007)",
       substituted("linear_history", kLoadCaps), {}, {}},
      {"none", Kind::sliding, [](const ModelConfig&) { return free_tangential(Kind::sliding); }, "free sliding",
       none("pair_style granular needs a tangential model"), {}, {}},
      {"linear_history", Kind::sliding, &make<SlidingLinearHistory>,
       "LAMMPS 2021 tangential linear_history: k_t = k_s, x_gamma_t = 0, capped at mu_s |F_ne + 2 Fc|",
       same("linear_history"), {}, {}},
      {"wada", Kind::twisting, &make<TwistingWada>,
       "twisting spring k_t = (16/3) G_t a0^3, limit 1/(16 pi) (Wada et al. 2007)", substituted("sds", kLoadCaps), {},
       {}},
      {"none", Kind::twisting, [](const ModelConfig&) { return free_tangential(Kind::twisting); }, "free twisting",
       same("none"), {}, {}},
      {"sds", Kind::twisting, &make<TwistingSds>,
       "LAMMPS 2021 twisting sds: k_twist = k_t (Wada), torque capped at mu_twist |F_ne + 2 Fc|", same("sds"), {}, {}},
      {"pd08", Kind::asperity, &make<AsperityPd08>,
       "plastic asperities: E_asp = eps pi a_max^2 removed at first contact (PD08 eqs. 4.7-4.10)",
       none("no asperity dissipation in LAMMPS"), {},
       [](const contact::PairProperties& p) {
         return contact::v_crit_asperity(p.asperity_epsilon, p.mu, p.jkr, contact::StickingEnergy::hysteresis_cycle,
                                         p.options.hertz_prefactor);
       }},
      {"none", Kind::asperity, &make<AsperityNone>, "no asperity dissipation", same("none"), {}, {}},
  };
  return table;
}

const RegistryEntry& registry_entry(Kind kind, const std::string& keyword) {
  for (const auto& e : registry())
    if (e.kind == kind && e.keyword == keyword) return e;
  throw InputError(std::string(to_string(kind)) + " sub-model", "\"" + keyword + "\"", keywords_of(kind));
}

std::string keywords_of(Kind kind) {
  std::string s;
  for (const auto& e : registry())
    if (e.kind == kind) s += (s.empty() ? "" : "|") + e.keyword;
  return s;
}

std::unique_ptr<SubModel> create_submodel(Kind kind, const std::string& keyword, const ModelConfig& cfg) {
  return registry_entry(kind, keyword).create(cfg);
}

std::string describe(const ModelConfig& cfg) {
  std::string s;
  for (Kind k : kKinds) {
    if (!s.empty()) s += ' ';
    s.append(to_string(k)).append("=").append(cfg[k]);
  }
  return s;
}

double sticking_velocity(const ModelConfig& cfg, const contact::PairProperties& p) {
  const auto& asp = registry_entry(Kind::asperity, cfg[Kind::asperity]);
  if (asp.sticking_velocity) return asp.sticking_velocity(p);
  const auto& normal = registry_entry(Kind::normal, cfg[Kind::normal]);
  if (!normal.cycle_energy) throw Error("registry: normal model " + normal.keyword + " has no cycle energy");
  return contact::v_crit_energy(normal.cycle_energy(p), p.mu);
}

const std::vector<ModelPreset>& model_presets() {
  static const std::vector<ModelPreset> table = {
      {"default",
       "the paper's model (PD08): JKR with hysteresis, weak damping, Wada rolling/sliding/twisting, plastic "
       "asperities (switched off for a material without a calibrated eps); what the table build runs",
       {"jkr", "pd08", "wada", "wada", "wada", "pd08"}},
      {"lammps-2021",
       "the deck `dustcake lammps export` writes for LAMMPS 29 Sep 2021 (damping velocity = pd08, x_gamma_t = 0)",
       {"jkr/lammps-2021", "pd08", "sds", "linear_history", "sds", "none"}},
      {"jkr-only", "the bare JKR contact: no damping, no tangential springs, no asperities",
       {"jkr", "none", "none", "none", "none", "none"}},
      {"elastic", "JKR with the three Wada springs, no damping and no asperities (a default-constructed ModelConfig)",
       {"jkr", "none", "wada", "wada", "wada", "none"}},
  };
  return table;
}

std::string preset_names() {
  std::string names;
  for (const auto& p : model_presets()) names += (names.empty() ? "" : "|") + p.name;
  return names;
}

void apply_preset(const std::string& name, ModelConfig& cfg) {
  for (const auto& p : model_presets())
    if (p.name == name) {
      cfg.keywords = p.keywords;
      return;
    }
  throw InputError("--model", "\"" + name + "\"", preset_names());
}

ModelConfig preset_for(const std::string& name, const Material& material) {
  ModelConfig cfg;
  apply_preset(name, cfg);
  if (name == "default" && !(material.asperity_epsilon > 0)) cfg[Kind::asperity] = "none";
  return cfg;
}

ModelConfig ModelConfig::normal_only() {
  ModelConfig c;
  apply_preset("jkr-only", c);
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
  m_normal = create_as<NormalModel>(Kind::normal, cfg[Kind::normal], cfg);
  m_damping = create_as<DampingModel>(Kind::damping, cfg[Kind::damping], cfg);
  m_rolling = create_as<TangentialModel>(Kind::rolling, cfg[Kind::rolling], cfg);
  m_sliding = create_as<TangentialModel>(Kind::sliding, cfg[Kind::sliding], cfg);
  m_twisting = create_as<TangentialModel>(Kind::twisting, cfg[Kind::twisting], cfg);
  m_asperity = create_as<AsperityModel>(Kind::asperity, cfg[Kind::asperity], cfg);
  // History offsets in slot order, except that the normal model's (a solver's warm start, not physics) comes
  // last, so that the tangential histories keep the offsets that checkpoints written without it have.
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

std::array<SubModel*, kKinds.size()> ContactModel::slots() const {
  return {m_normal.get(), m_damping.get(), m_rolling.get(), m_sliding.get(), m_twisting.get(), m_asperity.get()};
}

int ContactModel::add_pair_type(const contact::PairProperties& p) {
  const int pt = static_cast<int>(m_pairs.size());
  for (SubModel* s : slots()) s->precompute(pt, p);
  m_pairs.push_back(p);
  return pt;
}

void ContactModel::init_contact(ContactState& s) const {
  s.hist.fill(0.0);
  for (const SubModel* m : slots()) m->init_contact(s);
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
    if (c[Kind::normal] == r.normal && c[Kind::damping] == r.damping && c[Kind::rolling] == r.rolling &&
        c[Kind::sliding] == r.sliding && c[Kind::twisting] == r.twisting)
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

}  // namespace dustcake::nbody
