// cardan: simulate, draw and check 3D pendulums on universal joints.
//
// Exit status: 0 done; 1 the work failed (bad scene, numerical trouble, a failed check); 2 the
// command line is wrong (printed as "cardan: <command>: ..." with a did-you-mean).
#include <cstdio>
#include <exception>
#include <sstream>

#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/version.hpp"
#include "scene/table_reader.hpp"

namespace {

// The deepest subcommand the user named (for messages), or the app.
CLI::App* named_command(CLI::App& app) {
  CLI::App* cmd = &app;
  for (;;) {
    auto subs = cmd->get_subcommands();
    if (subs.empty()) return cmd;
    cmd = subs.front();
  }
}

// "--thredas" -> " (did you mean --threads?)" among the command's options.
std::string suggestion(CLI::App* cmd, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::Option* o : cmd->get_options())
    for (const auto& n : o->get_lnames()) names.push_back("--" + n);
  for (const CLI::App* s : cmd->get_subcommands({})) names.push_back(s->get_name());
  const auto near = cardan::nearest_word(word, names);
  return near ? " (did you mean " + *near + "?)" : "";
}

// The first word of the command line that is neither a global option (with its value) nor a
// command: what CLI11 calls "a subcommand is required" when the command is misspelt.
std::string unknown_word(CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    const std::string name = w.substr(0, w.find('='));
    const CLI::Option* o = name.starts_with("-") ? app.get_option_no_throw(name) : nullptr;
    if (!o) return w;
    if (o->get_expected_min() > 0 && name == w) ++i;  // its value is the next word
  }
  return "";
}

int usage_error(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  CLI::App* cmd = named_command(app);
  std::string message = e.what();
  if (cmd == &app && dynamic_cast<const CLI::RequiredError*>(&e)) {
    const std::string w = unknown_word(app, argc, argv);
    if (w.starts_with("-")) message = "unknown option " + w + suggestion(&app, w);
    else if (!w.empty()) message = "no command `" + w + "`" + suggestion(&app, w);
    else message = "a command is required: simulate, sweep, render, figure, ... (cardan --help lists them)";
  }
  if (const auto* extras = dynamic_cast<const CLI::ExtrasError*>(&e); extras) {
    // "The following argument was not expected: --thredas"
    // "The following arguments were not expected: 2 --thredas": name the first option among them.
    const auto colon = message.rfind(": ");
    std::istringstream words(colon == std::string::npos ? "" : message.substr(colon + 2));
    for (std::string w; words >> w;)
      if (w.starts_with("-")) {
        message = "unknown option " + w + suggestion(cmd, w);
        break;
      }
  }
  const std::string where = cmd == &app ? "" : cmd->get_name() + ": ";
  std::fprintf(stderr, "cardan: %s%s\n  (cardan %shelp for the usage)\n", where.c_str(), message.c_str(),
               cmd == &app ? "" : (cmd->get_name() + " --").c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  cardan::io::install_interrupt_cleanup();
  CLI::App app{
      "cardan: 3D physical pendulums on universal (Cardan-Hooke) joints, simulated and drawn off-screen.\n"
      "Example:\n"
      "  cardan simulate scenes/double.toml --set 'model.link[*].stiffness=36' --csv out/double.csv"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");
  cardan::app::add_simulate_command(app);
  cardan::app::add_sweep_command(app);
  cardan::app::add_lyapunov_command(app);
  cardan::app::add_attractors_command(app);
  cardan::app::add_scan_command(app);
#if CARDAN_WITH_GL
  cardan::app::add_render_command(app);
  cardan::app::add_figure_command(app);
  cardan::app::add_check_command(app);
#endif
  cardan::app::add_hash_command(app);
  cardan::app::add_bench_command(app);
  cardan::app::add_info_command(app);
  cardan::app::add_slurm_command(app);
  std::string help_for;
  CLI::App* help = app.add_subcommand("help", "Show the help of a command: cardan help render");
  help->add_option("command", help_for, "A cardan command");
  help->callback([&] {
    if (help_for.empty()) {
      std::fputs(app.help().c_str(), stdout);
      return;
    }
    for (CLI::App* s : app.get_subcommands({}))
      if (s->get_name() == help_for) {
        std::fputs(s->help().c_str(), stdout);
        return;
      }
    throw cardan::app::UsageError("no command `" + help_for + "`" + suggestion(&app, help_for));
  });
#if CARDAN_WITH_GL
  cardan::app::add_global_options(app);
#else
  app.set_version_flag("--version", [] { return "cardan " + std::string(cardan::io::build_version()) + "\nbuilt without GL"; });
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e, argc, argv);
  } catch (const cardan::app::Exit& e) {
    return e.code;
  } catch (const cardan::app::UsageError& e) {
    CLI::App* cmd = named_command(app);
    std::fprintf(stderr, "cardan: %s%s\n", cmd == &app ? "" : (cmd->get_name() + ": ").c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cardan: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
