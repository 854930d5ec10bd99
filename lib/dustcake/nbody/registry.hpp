#pragma once
// The single keyword -> sub-model table of the N-body engine (rows live in registry.cpp), the configuration
// that names one sub-model per kind, and the named presets. Physics is chosen here at run time; there is no
// preprocessor switch anywhere, and no sub-model keyword is tested outside this registry: what a sub-model
// means elsewhere (its LAMMPS form, the closed-form sticking threshold it implies) is a column of its row.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/submodel.hpp"

namespace dustcake {
struct Material;
}

namespace dustcake::nbody {

/// The kind named `name` ("normal", "damping", ...), or nothing.
std::optional<Kind> kind_of(std::string_view name);

/// Every kind, in slot order (the order of the CLI options, the describe() text and the checkpoints).
inline constexpr std::array<Kind, 6> kKinds = {Kind::normal,  Kind::damping,  Kind::rolling,
                                               Kind::sliding, Kind::twisting, Kind::asperity};

/// Names one sub-model per kind (keyed by Kind), plus the closed-form conventions used to build the pair
/// properties. A default-constructed ModelConfig is the `elastic` preset (JKR with the three Wada springs, no
/// damping, no asperities); the commands default to the `default` preset, the paper's model.
struct ModelConfig {
  std::array<std::string, kKinds.size()> keywords{"jkr", "none", "wada", "wada", "wada", "none"};
  contact::PairOptions pair_options;  //!< twisting modulus, rolling critical, eq. 4.9 prefactor
  double damping_decay = 0.95;      //!< pd08: fraction of the vibration energy removed ...
  double damping_periods = 100.0;   //!< ... within this many normal periods (PD08 eq. 4.11)

  std::string& operator[](Kind k) { return keywords[static_cast<std::size_t>(k)]; }
  const std::string& operator[](Kind k) const { return keywords[static_cast<std::size_t>(k)]; }
  bool operator==(const ModelConfig&) const = default;

  /// All sub-models off except the normal one (the `jkr-only` preset; tests of the bare JKR contact).
  static ModelConfig normal_only();
};

/// How LAMMPS 29 Sep 2021 `pair_style granular` (the Debian lmp) carries a sub-model over.
struct LammpsForm {
  enum class Status {
    same,         ///< LAMMPS runs exactly this sub-model (the lammps-2021 family of the engine)
    substituted,  ///< LAMMPS runs the engine's sub-model `keyword` instead (its own rules; `note` says how)
    none,         ///< LAMMPS has no such form: an --engine lammps run refuses it (or drops it, see lammps/)
  };
  Status status = Status::none;
  std::string keyword;  ///< the engine keyword LAMMPS is equivalent to (same: the row's own keyword)
  std::string note;     ///< substituted: what differs; none: why
};

/// One row of the registry.
struct RegistryEntry {
  std::string keyword;                           ///< e.g. "jkr", "pd08", "wada", "none"
  Kind kind;                                     ///< which slot it fills
  std::function<std::unique_ptr<SubModel>(const ModelConfig&)> create;
  std::string description;                       ///< one line, with the citation
  LammpsForm lammps;                             ///< its LAMMPS form
  /// Normal models: energy lost in one touch -> rupture cycle of a pair (the undamped head-on sticking
  /// threshold 1/2 mu v^2 = E) [J].
  std::function<double(const contact::PairProperties&)> cycle_energy;
  /// Asperity models that set the sticking threshold themselves: the closed-form v_crit [m/s].
  std::function<double(const contact::PairProperties&)> sticking_velocity;
};

/// A named set of keywords, one per kind (CLI `--model NAME`).
struct ModelPreset {
  std::string name, description;
  std::array<std::string, kKinds.size()> keywords;
};
/// The presets, in this order: "default" (the paper's model), "lammps-2021" (the LAMMPS-equivalent set),
/// "jkr-only", "elastic" (docs/engine.md "Presets").
const std::vector<ModelPreset>& model_presets();
/// Names of the presets, "a|b|c".
std::string preset_names();
/// Sets the six keywords of `cfg` from preset `name`; throws InputError naming --model and the presets.
void apply_preset(const std::string& name, ModelConfig& cfg);
/// The configuration of preset `name` for grains of `material`: as apply_preset, except that the paper's
/// plastic asperities are switched off for a material without a calibrated eps (asperity_epsilon = 0),
/// as the table build does (the asperity model needs eps > 0).
ModelConfig preset_for(const std::string& name, const Material& material);

/// All rows, in table order.
const std::vector<RegistryEntry>& registry();
/// The row (kind, keyword); throws InputError naming the kind's option and listing its keywords.
const RegistryEntry& registry_entry(Kind kind, const std::string& keyword);
/// Creates the sub-model (kind, keyword); throws InputError listing the keywords of that kind.
std::unique_ptr<SubModel> create_submodel(Kind kind, const std::string& keyword, const ModelConfig& cfg);
/// Keywords of one kind, "a|b|c".
std::string keywords_of(Kind kind);
/// "normal=jkr damping=none ..." (provenance, run keys, the CLI's text output).
std::string describe(const ModelConfig& cfg);

/// The closed-form critical sticking velocity matching the sub-models of `cfg` for a pair [m/s]: the asperity
/// model's own (PD08 eq. 4.10 root, contact::v_crit_asperity) when it sets one, else sqrt(2 E_cycle/mu) with
/// the normal model's cycle energy (dustcake's JKR: 0.93550 Fc delta_c; jkr/lammps-2021: 0.46201 Fc delta_c).
/// Damping is not in it (weak damping shifts it by < 1 %, docs/validation.md).
double sticking_velocity(const ModelConfig& cfg, const contact::PairProperties& pair);

/// The composed contact model: one sub-model per kind, their history offsets, and the pair-type table.
class ContactModel {
 public:
  explicit ContactModel(const ModelConfig& cfg);
  const ModelConfig& config() const { return m_cfg; }

  /// Registers a pair type and precomputes every sub-model for it; returns its index.
  int add_pair_type(const contact::PairProperties& p);
  const contact::PairProperties& pair(int pt) const { return m_pairs[pt]; }
  int pair_type_count() const { return static_cast<int>(m_pairs.size()); }

  const NormalModel& normal() const { return *m_normal; }
  const DampingModel& damping() const { return *m_damping; }
  const TangentialModel& rolling() const { return *m_rolling; }
  const TangentialModel& sliding() const { return *m_sliding; }
  const TangentialModel& twisting() const { return *m_twisting; }
  const AsperityModel& asperity() const { return *m_asperity; }
  /// Initialises the sub-model history of a new contact.
  void init_contact(ContactState& s) const;
  /// History doubles all sub-models use together (the engine stores this many per contact).
  int history_size() const { return m_history_size; }
  /// "normal=jkr damping=none ..." for provenance.
  std::string describe() const { return nbody::describe(m_cfg); }

 private:
  /// The sub-models in slot order (kKinds).
  std::array<SubModel*, kKinds.size()> slots() const;

  ModelConfig m_cfg;
  std::unique_ptr<NormalModel> m_normal;
  std::unique_ptr<DampingModel> m_damping;
  std::unique_ptr<TangentialModel> m_rolling, m_sliding, m_twisting;
  std::unique_ptr<AsperityModel> m_asperity;
  std::vector<contact::PairProperties> m_pairs;
  int m_history_size = 0;
};

}  // namespace dustcake::nbody
