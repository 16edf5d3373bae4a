#include "calibration.hpp"
#include "commands.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "staged_run.hpp"
#include "workflow_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <unistd.h>

namespace fs = std::filesystem;

namespace mush::driver {

namespace {
// Which executable runs which kind of workflow. A new kind is one line here.
const std::map<std::string, std::string>& runners() {
    static const std::map<std::string, std::string> r{{"coupled", "mush-couple"},
                                                      {"dem", "mush-dem"},
                                                      {"lbm", "mush-lbm"},
                                                      {"analysis", "mush-analyze"}};
    return r;
}
} // namespace

int cmd_run(const std::vector<std::string>& args) {
    if (args.empty() || args[0].rfind("--", 0) == 0)
        throw InputError("usage: mush run FILE.ini [--section.key=value ...] [--out DIR]");
    std::string file = args[0];
    if (!fs::exists(file) && fs::exists(fs::path(workflows_dir()) / file))
        file = (fs::path(workflows_dir()) / file).string();
    WorkflowFile wf = read_workflow(file);
    auto it = runners().find(wf.kind);
    if (it == runners().end() && wf.kind != "calibration") {
        std::string kinds;
        for (const auto& [k, v] : runners())
            kinds += (kinds.empty() ? "" : ", ") + k;
        throw InputError("file '" + file + "': [workflow] kind = '" + wf.kind +
                         "' is not known (known: " + kinds + ", calibration)");
    }
    std::string out;
    std::vector<std::string> pass;
    bool force = false;
    // `--section.key value` is `--section.key=value`: after the workflow file every word is an
    // option or an option's value. Joined here so that the driver reads what the stages read
    // (its fitted lattice took `--lattice.dx 2e-5` for the default 40 um, the run 20 um).
    std::vector<std::string> words = {args[0]};
    for (size_t i = 1; i < args.size(); ++i) {
        const std::string& a = args[i];
        const bool next_is_word = i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0;
        if (a.rfind("--", 0) != 0)
            throw InputError("'" + a + "': mush run takes one workflow file (" + args[0] +
                             "); options are --section.key=value");
        if (a.find('=') == std::string::npos && a != "--force" && next_is_word)
            words.push_back(a + "=" + args[++i]);
        else
            words.push_back(a);
    }
    for (size_t i = 1; i < words.size(); ++i) {
        if (words[i] == "--force") {
            force = true;
        } else if (words[i] == "--out") { // (`--out DIR` was joined above)
            throw InputError("--out needs a directory");
        } else if (words[i].rfind("--out=", 0) == 0) {
            out = words[i].substr(6);
        } else if (words[i].rfind("--workflow.", 0) == 0) {
            // The driver's own keys ([workflow] stages, lattice_margin) on the command line.
            const auto eq = words[i].find('=');
            if (eq == std::string::npos)
                throw InputError("'" + words[i] + "': expected --workflow.key=value");
            const std::string key = words[i].substr(11, eq - 11);
            if (key == "kind")
                throw InputError("'" + words[i] + "': a workflow's kind is its file's");
            apply_workflow_key(wf, key, words[i].substr(eq + 1), "command line");
        } else {
            pass.push_back(words[i]);
        }
    }
    if (out.empty())
        out = (fs::path("runs") / fs::path(file).stem()).string();
    if (wf.kind == "calibration") {
        if (!wf.stages.empty())
            throw InputError("file '" + file + "': a calibration's evaluations run " +
                             "calibration.stages; [workflow] stages is for kind = coupled");
        return run_calibration(wf, out, pass, force);
    }
    if (!wf.stages.empty()) {
        if (wf.kind != "coupled")
            throw InputError("file '" + file + "': [workflow] stages are for kind = coupled");
        return run_staged(wf, out, pass, force);
    }
    if (force)
        throw InputError("--force applies to workflows in stages ([workflow] stages = ...)");
    RunDirectory rd(out);
    // The run keeps its exact input, less the [workflow] section the driver consumed.
    std::string input = (fs::path(out) / "input.ini").string();
    write_file_atomic(input, "# from " + fs::absolute(file).string() + "\n" + wf.body);
    rd.log().line("mush run " + file + " (kind " + wf.kind + ") -> " + it->second);

    std::string exe = (fs::path(bin_dir()) / it->second).string();
    if (::access(exe.c_str(), X_OK) != 0)
        throw RuntimeFailure("workflow kind '" + wf.kind + "' needs " + exe +
                             ", which is not built");
    std::vector<std::string> argv_s{exe, input};
    argv_s.insert(argv_s.end(), pass.begin(), pass.end());
    argv_s.push_back("--out=" + out);
    std::vector<char*> argv;
    for (auto& s : argv_s)
        argv.push_back(s.data());
    argv.push_back(nullptr);
    std::fflush(nullptr);
    ::execv(exe.c_str(), argv.data());
    throw RuntimeFailure("cannot start " + exe);
}

int cmd_list(const std::vector<std::string>&) {
    fs::path root = workflows_dir();
    std::vector<std::pair<std::string, std::string>> rows;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.path().extension() != ".ini")
            continue;
        std::string rel = fs::relative(e.path(), root).string();
        try {
            WorkflowFile wf = read_workflow(e.path().string());
            rows.emplace_back(rel, "[" + wf.kind + "] " + wf.description);
        } catch (const std::exception& ex) {
            rows.emplace_back(rel, std::string("(unreadable: ") + ex.what() + ")");
        }
    }
    std::sort(rows.begin(), rows.end());
    for (const auto& [name, desc] : rows)
        std::printf("%-36s %s\n", name.c_str(), desc.c_str());
    return 0;
}

} // namespace mush::driver
