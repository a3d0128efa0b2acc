// The program's command line: the subcommands of commands.hpp, parsed by
// CLI11, and the one given run.
#include "commands.hpp"

#include <cmath>
#include <string>

namespace cddr::cli {

namespace {

CLI::Validator numberCheck(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || !std::isfinite(v)) return "`" + text + "` is not a finite number";
        if (positive ? !(v > 0) : !(v >= 0)) return text + (positive ? " must be > 0" : " must be >= 0");
        return "";
      },
      positive ? "POSITIVE" : "NONNEGATIVE");
}

}  // namespace

const CLI::Validator& nonNegativeNumber() {
  static const CLI::Validator v = numberCheck(false);
  return v;
}
const CLI::Validator& positiveNumber() {
  static const CLI::Validator v = numberCheck(true);
  return v;
}

int main(int argc, char** argv) {
  CLI::App app{"cddr: planar cable-direct-driven robot simulator (Simbody plugin)"};
  app.require_subcommand(1);
  // In the order --help lists them; run last below, the nested sweep
  // subcommands before `sweep` itself.
  const Subcommand run = addRun(app), check = addCheck(app), report = addReport(app), workspace = addWorkspace(app);
  std::vector<Subcommand> commands = addSweep(app);
  for (const Subcommand& c : {workspace, check, report, run}) commands.push_back(c);

  // Bad arguments exit 2, as a rejected scenario does (CLI11's own codes
  // are 100 and up); --help exits 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  for (const Subcommand& c : commands)
    if (c.app->parsed()) return c.run();
  return 2;  // not reached: a subcommand is required
}

}  // namespace cddr::cli
