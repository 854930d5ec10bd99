#pragma once
// The single keyword -> sub-model table of the N-body engine (rows live in registry.cpp), and the
// configuration that names one sub-model per kind. Physics is chosen here at run time; there is no
// preprocessor switch anywhere.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/submodel.hpp"

namespace dustcake::nbody {

/// Names one sub-model per kind, plus the closed-form conventions used to build the pair properties.
struct ModelConfig {
  std::string normal = "jkr";       //!< normal: jkr | jkr/lammps-2021
  std::string damping = "none";     //!< damping: none | pd08 | viscoelastic
  std::string rolling = "wada";     //!< rolling: wada | none | sds
  std::string sliding = "wada";     //!< sliding: wada | none | linear_history
  std::string twisting = "wada";    //!< twisting: wada | none | sds
  std::string asperity = "none";    //!< asperity: pd08 | none
  contact::PairOptions pair_options;  //!< twisting modulus, rolling critical, eq. 4.9 prefactor
  double damping_decay = 0.95;      //!< pd08: fraction of the vibration energy removed ...
  double damping_periods = 100.0;   //!< ... within this many normal periods (PD08 eq. 4.11)

  /// All sub-models off except the normal one (for tests of the bare JKR contact).
  static ModelConfig normal_only();
};

/// One row of the registry.
struct RegistryEntry {
  std::string keyword;                           ///< e.g. "jkr", "pd08", "wada", "none"
  Kind kind;                                     ///< which slot it fills
  std::function<std::unique_ptr<SubModel>(const ModelConfig&)> create;
  std::string description;                       ///< one line, with the citation
};

/// A named set of keywords, one per kind (CLI `--model NAME`).
struct ModelPreset {
  std::string name, description;
  std::string normal, damping, rolling, sliding, twisting, asperity;
};
/// The presets: "default" and "lammps-2021" (the LAMMPS-equivalent set, docs/engine.md).
const std::vector<ModelPreset>& model_presets();
/// Sets the six keywords of `cfg` from preset `name`; throws InputError listing the presets.
void apply_preset(const std::string& name, ModelConfig& cfg);

/// All rows, in table order.
const std::vector<RegistryEntry>& registry();
/// Creates the sub-model (kind, keyword); throws InputError listing the keywords of that kind.
std::unique_ptr<SubModel> create_submodel(Kind kind, const std::string& keyword, const ModelConfig& cfg);
/// Keywords of one kind, "a|b|c".
std::string keywords_of(Kind kind);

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
  std::string describe() const;

 private:
  ModelConfig m_cfg;
  std::unique_ptr<NormalModel> m_normal;
  std::unique_ptr<DampingModel> m_damping;
  std::unique_ptr<TangentialModel> m_rolling, m_sliding, m_twisting;
  std::unique_ptr<AsperityModel> m_asperity;
  std::vector<contact::PairProperties> m_pairs;
  int m_history_size = 0;
};

}  // namespace dustcake::nbody
