// src/cli/output_file.hpp: an output that is an input (the same path, a symlink, a hard link) or another
// output is refused naming both options; a file is replaced whole or not at all, with no temporary file
// left behind, its symlink kept and its mode as a new file or the old one had it.

#include "output_file.hpp"

#include "support/scratch.hpp"

#include <allan/error.hpp>

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using allan::cli::FileArgument;
using allan::cli::OutputFile;
using allan::cli::require_distinct_files;

// A fresh, empty folder of this process for one test.
class OutputFileTest : public testing::Test {
protected:
    void SetUp() override {
        dir_ = allan::test::scratch_path(testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (fs::path(dir_) / name).string(); }
    void make(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
    std::string read(const std::string& name) const {
        std::ifstream in(path(name));
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
    std::vector<std::string> entries() const {  // hidden ones too: a temporary file is one
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    // The message of the invalid_argument that require_distinct_files throws, "" when it throws none.
    static std::string refusal(const std::vector<FileArgument>& in, const std::vector<FileArgument>& out) {
        try {
            require_distinct_files(in, out);
            return "";
        } catch (const allan::invalid_argument& e) {
            return e.what();
        }
    }

    std::string dir_;
};

TEST_F(OutputFileTest, AnOutputThatIsAnInputIsRefusedNamingBoth) {
    make("in.pos", "data\n");
    fs::create_symlink(path("in.pos"), path("link.pos"));
    fs::create_hard_link(path("in.pos"), path("hard.pos"));
    const std::vector<FileArgument> in = {{"--input", path("in.pos")}};
    for (const std::string& out : {path("in.pos"), path("link.pos"), path("hard.pos"), dir_ + "/./in.pos"}) {
        const std::string why = refusal(in, {{"--output", out}});
        EXPECT_NE(why.find("--output '" + out + "'"), std::string::npos) << why;
        EXPECT_NE(why.find("--input '" + path("in.pos") + "'"), std::string::npos) << why;
    }
    // Through a symlink given as the input, the other way round.
    EXPECT_NE(refusal({{"--input", path("link.pos")}}, {{"--output", path("in.pos")}}), "");
    EXPECT_EQ(read("in.pos"), "data\n");
}

TEST_F(OutputFileTest, OtherFilesAndOutputsNotYetMadeAreFine) {
    make("in.pos", "data\n");
    make("old.txt", "old\n");
    EXPECT_EQ(refusal({{"--input", path("in.pos")}}, {{"--output", path("old.txt")}}), "");
    EXPECT_EQ(refusal({{"--input", path("in.pos")}}, {{"--output", path("new.txt")}}), "");
    // Unset options and standard streams are no files.
    EXPECT_EQ(refusal({{"--input", "-"}, {"--ref-file", ""}}, {{"--output", ""}, {"--plot", "-"}, {"--psd-plot", "-"}}), "");
}

TEST_F(OutputFileTest, TwoOutputsOfOneFileAreRefused) {
    const std::string why = refusal({}, {{"--plot", path("x.svg")}, {"--psd-plot", path("x.svg")}});
    EXPECT_NE(why.find("--plot '" + path("x.svg") + "' and --psd-plot '" + path("x.svg") + "'"), std::string::npos) << why;
    EXPECT_NE(refusal({}, {{"--plot", path("x.svg")}, {"--psd-plot", dir_ + "/sub/../x.svg"}}), "") << "one file, spelled twice";
    make("x.svg", "old");
    fs::create_symlink(path("x.svg"), path("y.svg"));
    EXPECT_NE(refusal({}, {{"--plot", path("x.svg")}, {"--psd-plot", path("y.svg")}}), "");
    EXPECT_EQ(refusal({}, {{"--plot", path("x.svg")}, {"--psd-plot", path("z.svg")}}), "");
}

TEST_F(OutputFileTest, CommitReplacesTheFileAndLeavesNoTemporary) {
    make("out.txt", "old\n");
    OutputFile f(path("out.txt"));
    f.write("new ");
    f.write("text\n");
    EXPECT_EQ(read("out.txt"), "old\n") << "replaced before commit";
    EXPECT_EQ(entries().size(), 2u) << "the temporary file lies beside it";
    f.commit();
    EXPECT_EQ(read("out.txt"), "new text\n");
    EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(OutputFileTest, AnUncommittedFileLeavesTheOldOne) {
    make("out.txt", "old\n");
    {
        OutputFile f(path("out.txt"));
        f.write("half of it");
    }  // as when an exception passes
    EXPECT_EQ(read("out.txt"), "old\n");
    EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(OutputFileTest, ASymlinkKeepsPointingAtTheReplacedFile) {
    make("target.txt", "old\n");
    fs::create_symlink(path("target.txt"), path("link.txt"));
    allan::cli::write_output(path("link.txt"), "new\n");
    EXPECT_TRUE(fs::is_symlink(path("link.txt")));
    EXPECT_EQ(read("target.txt"), "new\n");
    EXPECT_EQ(entries(), (std::vector<std::string>{"link.txt", "target.txt"}));
}

TEST_F(OutputFileTest, ModesAsANewFileOrTheOldOne) {
    const mode_t mask = ::umask(022);
    allan::cli::write_output(path("new.txt"), "x");
    make("old.txt", "y");
    fs::permissions(path("old.txt"), fs::perms::owner_read | fs::perms::owner_write);
    allan::cli::write_output(path("old.txt"), "z");
    ::umask(mask);
    EXPECT_EQ(fs::status(path("new.txt")).permissions(), fs::perms(0644));
    EXPECT_EQ(fs::status(path("old.txt")).permissions(), fs::perms(0600));
}

TEST_F(OutputFileTest, FailuresNameThePathAndLeaveNothing) {
    const std::string missing = path("no-such-folder/out.txt");
    try {
        OutputFile f(missing);
        FAIL() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind(missing + ": cannot create a file in its folder: ", 0), 0u) << e.what();
    }
    fs::create_directory(path("folder"));  // a path that cannot be replaced by a file
    try {
        allan::cli::write_output(path("folder"), "text");
        FAIL() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path("folder") + ": cannot replace: ", 0), 0u) << e.what();
    }
    EXPECT_TRUE(fs::is_directory(path("folder")));
    EXPECT_EQ(entries(), std::vector<std::string>{"folder"});
}

}  // namespace
