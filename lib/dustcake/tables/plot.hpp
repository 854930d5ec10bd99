#pragma once
// SVG plot of one table quantity (`table show`, `table build --plot-prefix`): the table curve (dense evaluation
// with the table's interpolation) with its sigma band, the raw samples, the fits of that quantity and extra series.
#include <string>
#include <vector>

#include "dustcake/io/plot.hpp"
#include "dustcake/tables/table.hpp"

namespace dustcake::tables {

void plot_quantity(const Table& t, const Quantity& q, const std::string& out, const std::vector<io::Series>& extra = {},
                   bool raw_samples = true);

}  // namespace dustcake::tables
