// Regenerates the reference tables of the documentation from their one
// definition: the key tables of scenarios/README.md from the declared schema
// (scenarios/loader/scenario_schema.hpp), the tables of timeseries.csv's
// columns and summary.json's numbers in README.md from the run-output
// contract (scenarios/outputs/run_files.hpp):
//
//   build/cddr_scenario_reference scenarios/README.md     rewrite the tables
//   build/cddr_scenario_reference README.md
//   build/cddr_scenario_reference --check FILE            exit 1 if they differ
//
// The prose around the tables is kept; each table sits between markers
// (`<!-- keys: SECTION -->` / `<!-- /keys -->`, `<!-- timeseries.csv -->` /
// `<!-- /timeseries.csv -->`, `<!-- summary.json -->` / `<!-- /summary.json -->`).
#include "run_files.hpp"
#include "scenario_schema.hpp"

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::string(argv[1]) == "--check";
  if (argc != 2 && !check) {
    std::cerr << "usage: " << argv[0] << " [--check] scenarios/README.md\n";
    return 2;
  }
  const std::string path = argv[argc - 1];
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << path << ": cannot read\n";
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    // scenarios/README.md holds the key tables; the top README the outputs'.
    const bool keys = text.str().find("<!-- keys: ") != std::string::npos;
    const std::string updated = keys ? cddr::scenario::schema::withReferenceTables(text.str())
                                     : cddr::runfiles::withOutputTables(text.str());
    if (check) {
      if (updated == text.str()) return 0;
      std::cerr << path << ": the reference tables differ from their definition; run " << argv[0] << " " << path
                << "\n";
      return 1;
    }
    std::ofstream(path, std::ios::binary) << updated;
  } catch (const std::exception& e) {
    std::cerr << path << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}
