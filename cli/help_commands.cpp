// `cgpip help COMMAND...` and `cgpip completion bash`: both read the command tree that the subcommands
// registered, so the help and the completion never disagree with the options cgpip actually takes.

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"

namespace cgpip {

namespace {

std::vector<CLI::App*> subcommands_of(CLI::App& app) {
  return app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty(); });
}

std::string names_of(CLI::App& app) {
  std::string out;
  for (CLI::App* s : subcommands_of(app)) out += (out.empty() ? "" : " ") + s->get_name();
  return out;
}

// Every long and short option name of one command, and --help.
std::string options_of(const CLI::App& app) {
  std::string out = "--help";
  for (const CLI::Option* o : app.get_options()) {
    for (const auto& l : o->get_lnames())
      if (l != "help") out += " --" + l;
    for (const auto& s : o->get_snames())
      if (s != "h") out += " -" + s;
  }
  return out;
}

// One `case` arm per command path ("island", "localise train"): the words a completion offers there.
void completion_cases(CLI::App& app, const std::string& path, std::ostringstream& out) {
  for (CLI::App* s : subcommands_of(app)) {
    const std::string here = path.empty() ? s->get_name() : path + " " + s->get_name();
    const std::string words = names_of(*s) + (subcommands_of(*s).empty() ? "" : " ") + options_of(*s);
    out << "    \"" << here << "\") words=\"" << words << "\" ;;\n";
    completion_cases(*s, here, out);
  }
}

std::string bash_completion(CLI::App& root) {
  std::ostringstream cases;
  completion_cases(root, "", cases);
  std::ostringstream out;
  out << "# bash completion for cgpip, written by `cgpip completion bash` from its own option definitions.\n"
         "_cgpip() {\n"
         "  local cur=${COMP_WORDS[COMP_CWORD]} path=\"\" words i w\n"
         "  # The command path so far: the words before the cursor that are (sub)command names.\n"
         "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
         "    w=${COMP_WORDS[i]}\n"
         "    [[ $w == -* ]] && continue\n"
         "    case \"${path:+$path }$w\" in\n";
  std::istringstream arms(cases.str());
  for (std::string line; std::getline(arms, line);) {
    const auto q = line.find('"', 5);
    out << "      " << line.substr(4, q - 4 + 1) << ") path=\"${path:+$path }$w\" ;;\n";
  }
  out << "    esac\n"
         "  done\n"
         "  case \"$path\" in\n"
         "    \"\") words=\""
      << names_of(root) << " " << options_of(root) << "\" ;;\n"
      << cases.str()
      << "  esac\n"
         "  # Options and command names where the word starts like one; files and folders otherwise.\n"
         "  if [[ $cur == -* || -z $path ]]; then\n"
         "    mapfile -t COMPREPLY < <(compgen -W \"$words\" -- \"$cur\")\n"
         "  else\n"
         "    mapfile -t COMPREPLY < <(compgen -W \"$words\" -- \"$cur\"; compgen -f -- \"$cur\")\n"
         "  fi\n"
         "}\n"
         "complete -o filenames -F _cgpip cgpip\n";
  return out.str();
}

}  // namespace

void add_help_commands(CLI::App& app) {
  auto words = std::make_shared<std::vector<std::string>>();
  auto* help =
      app.add_subcommand("help", "Show the options of a command: cgpip help island, cgpip help localise train");
  help->add_option("COMMAND", *words, "The command, and its subcommand if it has one");
  help->callback([&app, words] {
    CLI::App* at = &app;
    for (const auto& w : *words) {
      CLI::App* next = nullptr;
      for (CLI::App* s : subcommands_of(*at))
        if (s->get_name() == w) next = s;
      if (!next)
        throw UsageError("no command '" + w + "'" + (at == &app ? "" : " under '" + at->get_name() + "'") +
                         "; the commands are: " + names_of(*at));
      at = next;
    }
    std::cout << at->help();
  });

  auto shell = std::make_shared<std::string>();
  auto* completion = app.add_subcommand("completion", "Print a shell completion script: cgpip completion bash");
  completion->add_option("SHELL", *shell, "bash")->required()->check(CLI::IsMember({"bash"}));
  // The callback holds `shell`, which the option writes into, for as long as the command tree lives.
  completion->callback([&app, shell] { std::cout << bash_completion(app); });
}

}  // namespace cgpip
