#include "transport/security_properties.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace tagfleet::transport {
namespace {

namespace fs = std::filesystem;

class SecurityPropertiesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tagfleet-security-properties-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const char* f : {"ca.pem", "cert.pem"}) std::ofstream(dir_ / f) << "x";
  }
  void TearDown() override { fs::remove_all(dir_); }
  void WriteProperties(const std::string& text) {
    std::ofstream(dir_ / std::string(kSecurityPropertiesFile)) << text;
  }
  std::string Value(const std::vector<SecurityProperty>& props, const std::string& name) {
    for (const SecurityProperty& p : props)
      if (p.name == name) return p.value;
    return "<absent>";
  }
  fs::path dir_;
};

TEST_F(SecurityPropertiesTest, FilesBecomeAbsoluteUrisAndPluginsAreAdded) {
  WriteProperties(
      "# comment\n\n"
      "dds.sec.auth.identity_ca = ca.pem\n"
      "dds.sec.auth.identity_certificate=" +
      (dir_ / "cert.pem").string() + "\n");
  StatusOr<std::vector<SecurityProperty>> props = ReadSecurityProperties(dir_, "/plugins");
  ASSERT_TRUE(props.ok()) << props.status().ToString();
  EXPECT_EQ(Value(*props, "dds.sec.auth.identity_ca"), "file:" + (dir_ / "ca.pem").string());
  EXPECT_EQ(Value(*props, "dds.sec.auth.identity_certificate"),
            "file:" + (dir_ / "cert.pem").string());
  EXPECT_EQ(Value(*props, "dds.sec.auth.library.path"), "/plugins/libdds_security_auth.so");
  EXPECT_EQ(Value(*props, "dds.sec.access.library.init"), "init_access_control");
  EXPECT_EQ(Value(*props, "dds.sec.crypto.library.finalize"), "finalize_crypto");
  EXPECT_EQ(props->size(), 2u + 9u);
}

TEST_F(SecurityPropertiesTest, WithoutPluginDirectoryTheBareNamesAndTheFilesOwnPathsStay) {
  WriteProperties("dds.sec.crypto.library.path=/opt/my_crypto.so\n");
  StatusOr<std::vector<SecurityProperty>> props = ReadSecurityProperties(dir_, "");
  ASSERT_TRUE(props.ok()) << props.status().ToString();
  EXPECT_EQ(Value(*props, "dds.sec.auth.library.path"), "dds_security_auth");
  EXPECT_EQ(Value(*props, "dds.sec.crypto.library.path"), "/opt/my_crypto.so");
  EXPECT_EQ(Value(*props, "dds.sec.crypto.library.init"), "init_crypto");
}

TEST_F(SecurityPropertiesTest, RefusesMissingFilesAndMalformedLines) {
  EXPECT_EQ(ReadSecurityProperties(dir_ / "nowhere", "").status().code(), StatusCode::kNotFound);
  WriteProperties("dds.sec.auth.private_key=key.pem\n");
  EXPECT_EQ(ReadSecurityProperties(dir_, "").status().code(), StatusCode::kNotFound);
  for (const char* bad : {"no equals sign\n", "dds.other=1\n", "dds.sec.auth.identity_ca=\n",
                          "dds.sec.auth.identity_ca=ca.pem\ndds.sec.auth.identity_ca=ca.pem\n"}) {
    WriteProperties(bad);
    EXPECT_EQ(ReadSecurityProperties(dir_, "").status().code(), StatusCode::kInvalidArgument)
        << bad;
  }
}

}  // namespace
}  // namespace tagfleet::transport
