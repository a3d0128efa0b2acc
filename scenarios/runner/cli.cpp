// The program's command line: the subcommands of commands.hpp, parsed by
// CLI11, and the one given run.
#include "commands.hpp"

namespace cddr::cli {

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
