// Security of synergosd over a real loopback socket: TLS, mutual TLS, the bearer token and the
// refusal to listen on a non-loopback address without TLS. The certificates (a CA, the server's,
// a client's, and a client's from another CA) are made at test time with the openssl command.
// Every case is checked with the generated C++ client and with the `synergos` CLI.

#include <fcntl.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "server_process.h"
#include "synergos/v1/scene.grpc.pb.h"

namespace synergos {
namespace {

namespace v1 = synergos::v1;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool Has(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

struct Outcome {
  int code = -1;
  std::string out, err;
  std::string Describe() const {
    return "exit " + std::to_string(code) + "\nstdout:\n" + out + "\nstderr:\n" + err;
  }
};

// Runs `args` (argv[0] is the program) with stdout and stderr captured.
Outcome RunProgram(const std::vector<std::string>& args, const std::string& dir) {
  const std::string out_path = dir + "/stdout", err_path = dir + "/stderr";
  Outcome r;
  r.code = test::RunCaptured(args, out_path, err_path, [] {
    for (const char* v : {"SYNERGOS_SERVER", "SYNERGOS_TOKEN", "SYNERGOS_TOKEN_FILE", "SYNERGOS_CA",
                          "SYNERGOS_CERT", "SYNERGOS_KEY"}) {
      ::unsetenv(v);
    }
  });
  r.out = Slurp(out_path);
  r.err = Slurp(err_path);
  return r;
}

// The throwaway PKI of the suite: ca.pem signs server.pem (localhost, 127.0.0.1) and client.pem;
// rogue-ca.pem signs rogue.pem, a client certificate the server must not accept.
void MakeCertificates(const std::string& dir) {
  const std::string ec = " -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
  std::ofstream(dir + "/server.ext")
      << "subjectAltName=DNS:localhost,IP:127.0.0.1\nextendedKeyUsage=serverAuth\n";
  std::ofstream(dir + "/client.ext") << "extendedKeyUsage=clientAuth\n";
  const std::string script =
      "set -e; cd '" + dir +
      "'\n"
      "ca() { openssl req -x509" +
      ec +
      " -keyout $1.key -out $1.pem -days 2 -subj \"/CN=$2\" "
      "-addext basicConstraints=critical,CA:TRUE -addext keyUsage=critical,keyCertSign,cRLSign; }\n"
      "leaf() { openssl req" +
      ec +
      " -keyout $1.key -out $1.csr -subj \"/CN=$2\"; "
      "openssl x509 -req -in $1.csr -CA $3.pem -CAkey $3.key -CAcreateserial -out $1.pem -days 2 -extfile "
      "$4; }\n"
      "ca ca 'Synergos test CA'\n"
      "ca rogue-ca 'Another CA'\n"
      "leaf server localhost ca server.ext\n"
      "leaf client synergos-test-client ca client.ext\n"
      "leaf rogue synergos-test-client rogue-ca client.ext\n";
  std::ofstream(dir + "/make.sh") << script;
  const Outcome r = RunProgram({"/bin/sh", dir + "/make.sh"}, dir);
  ASSERT_EQ(r.code, 0) << "openssl failed (Debian package openssl, deploy/install-deps.sh test)\n"
                       << r.Describe();
}

std::shared_ptr<grpc::ChannelCredentials> Tls(const std::string& dir, const std::string& client = "") {
  grpc::SslCredentialsOptions o;
  o.pem_root_certs = Slurp(dir + "/ca.pem");
  if (!client.empty()) {
    o.pem_cert_chain = Slurp(dir + "/" + client + ".pem");
    o.pem_private_key = Slurp(dir + "/" + client + ".key");
  }
  return grpc::SslCredentials(o);
}

// Scene.GetSceneVersion over `creds`, with `authorization` metadata when `token` is not empty.
grpc::Status Call(const std::string& address, const std::shared_ptr<grpc::ChannelCredentials>& creds,
                  const std::string& authorization = "") {
  auto stub = v1::Scene::NewStub(grpc::CreateChannel(address, creds));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  if (!authorization.empty()) ctx.AddMetadata("authorization", authorization);
  v1::GetSceneVersionRequest r;
  v1::GetSceneVersionResponse out;
  const grpc::Status s = stub->GetSceneVersion(&ctx, r, &out);
  if (s.ok()) {
    EXPECT_GE(out.version(), 1u);
  }
  return s;
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::MakeTempDir("synergos-security"));
    MakeCertificates(*dir_);
    std::ofstream(*dir_ + "/token") << kToken << "\n";
    // TLS (no client certificates) and a bearer token, from a configuration file, on every
    // interface: a non-loopback address is allowed with TLS. The test connects over loopback.
    std::ofstream(*dir_ + "/tls.json")
        << "{\"tls\": {\"cert_file\": \"" << *dir_ << "/server.pem\", \"key_file\": \"" << *dir_
        << "/server.key\"}, \"auth\": {\"bearer_token_file\": \"" << *dir_ << "/token\"}}";
    test::ServerOptions tls;
    tls.listen = "0.0.0.0:0";
    tls.credentials = Tls(*dir_);
    tls_ = new test::ServerProcess(*dir_, {"--config", *dir_ + "/tls.json", "--workers", "1"}, tls);
    // Mutual TLS from the flags.
    test::ServerOptions mtls;
    mtls.credentials = Tls(*dir_, "client");
    mtls_ = new test::ServerProcess(
        *dir_,
        {"--tls-cert", *dir_ + "/server.pem", "--tls-key", *dir_ + "/server.key", "--tls-client-ca",
         *dir_ + "/ca.pem", "--require-client-cert", "--workers", "1"},
        mtls);
  }
  static void TearDownTestSuite() {
    delete tls_;
    delete mtls_;
    std::system(("rm -rf '" + *dir_ + "'").c_str());
    delete dir_;
  }
  static Outcome Cli(const std::vector<std::string>& args) {
    std::vector<std::string> all = {SYNERGOS_CLI_PATH, "--timeout", "5"};
    all.insert(all.end(), args.begin(), args.end());
    return RunProgram(all, *dir_);
  }
  static std::string File(const std::string& name) { return *dir_ + "/" + name; }

  static constexpr const char* kToken = "s3cret-token-for-tests";
  static std::string* dir_;
  static test::ServerProcess* tls_;
  static test::ServerProcess* mtls_;
};
std::string* SecurityTest::dir_ = nullptr;
test::ServerProcess* SecurityTest::tls_ = nullptr;
test::ServerProcess* SecurityTest::mtls_ = nullptr;

TEST_F(SecurityTest, TlsCallWorksAndPlaintextIsRefused) {
  const std::string bearer = std::string("Bearer ") + kToken;
  EXPECT_TRUE(Call(tls_->address(), Tls(*dir_), bearer).ok());
  // A plaintext client does not get an answer from a TLS port.
  const grpc::Status plain = Call(tls_->address(), grpc::InsecureChannelCredentials(), bearer);
  EXPECT_EQ(plain.error_code(), grpc::StatusCode::UNAVAILABLE) << plain.error_message();
  // A client that does not trust the server's CA (the other CA as its roots) refuses the server.
  grpc::SslCredentialsOptions other;
  other.pem_root_certs = Slurp(File("rogue-ca.pem"));
  EXPECT_EQ(Call(tls_->address(), grpc::SslCredentials(other), bearer).error_code(),
            grpc::StatusCode::UNAVAILABLE);

  Outcome r =
      Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "--token", kToken, "scene", "version"});
  EXPECT_EQ(r.code, 0) << r.Describe();
  r = Cli({"--server", tls_->address(), "--token", kToken, "scene", "version"});  // plaintext
  EXPECT_EQ(r.code, 4) << r.Describe();
  EXPECT_TRUE(Has(r.err, "UNAVAILABLE")) << r.Describe();
  // The name the certificate carries, when connecting by another one.
  r = Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "--tls-server-name", "localhost",
           "--token-file", File("token"), "scene", "version"});
  EXPECT_EQ(r.code, 0) << r.Describe();
  r = Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "--tls-server-name", "synergos.example",
           "--token", kToken, "scene", "version"});
  EXPECT_EQ(r.code, 4) << r.Describe();
}

TEST_F(SecurityTest, BearerToken) {
  const auto creds = Tls(*dir_);
  grpc::Status s = Call(tls_->address(), creds);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Has(s.error_message(), "authorization")) << s.error_message();
  s = Call(tls_->address(), creds, "Bearer wrong-token");
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Has(s.error_message(), "not valid")) << s.error_message();
  s = Call(tls_->address(), creds, std::string(kToken));  // no "Bearer " scheme
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  s = Call(tls_->address(), creds, std::string("Bearer ") + kToken + "x");  // a longer token
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Call(tls_->address(), creds, std::string("Bearer ") + kToken).ok());

  // Health is not covered by the token (it reveals no data).
  Outcome r = Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "health"});
  EXPECT_EQ(r.code, 0) << r.Describe();
  r = Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "scene", "version"});
  EXPECT_EQ(r.code, 7) << r.Describe();
  EXPECT_TRUE(Has(r.err, "UNAUTHENTICATED")) << r.Describe();
  r = Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "--token", "wrong", "--json", "scene",
           "version"});
  EXPECT_EQ(r.code, 7) << r.Describe();
  EXPECT_TRUE(Has(r.out, "\"UNAUTHENTICATED\"")) << r.Describe();
  r = Cli({"--server", tls_->address(), "--ca", File("ca.pem"), "--token", kToken, "robot", "info"});
  EXPECT_EQ(r.code, 0) << r.Describe();
  EXPECT_TRUE(Has(r.out, "madar")) << r.Describe();
}

TEST_F(SecurityTest, MutualTls) {
  EXPECT_TRUE(Call(mtls_->address(), Tls(*dir_, "client")).ok());
  // Without a client certificate, and with one from another CA: the handshake fails.
  EXPECT_EQ(Call(mtls_->address(), Tls(*dir_)).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(Call(mtls_->address(), Tls(*dir_, "rogue")).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(Call(mtls_->address(), grpc::InsecureChannelCredentials()).error_code(),
            grpc::StatusCode::UNAVAILABLE);

  const std::vector<std::string> base = {"--server", mtls_->address(), "--ca", File("ca.pem")};
  auto cli = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    extra.insert(extra.end(), {"scene", "version"});
    return Cli(extra);
  };
  Outcome r = cli({"--cert", File("client.pem"), "--key", File("client.key")});
  EXPECT_EQ(r.code, 0) << r.Describe();
  r = cli({});
  EXPECT_EQ(r.code, 4) << r.Describe();
  r = cli({"--cert", File("rogue.pem"), "--key", File("rogue.key")});
  EXPECT_EQ(r.code, 4) << r.Describe();
  r = cli({"--cert", File("client.pem")});  // a certificate without its key: nothing is sent
  EXPECT_EQ(r.code, 2) << r.Describe();
  EXPECT_TRUE(Has(r.err, "--key")) << r.Describe();
}

TEST_F(SecurityTest, NonLoopbackNeedsTlsOrInsecure) {
  for (const char* address : {"0.0.0.0:0", "[::]:0", "192.0.2.1:50051"}) {
    const Outcome r = RunProgram({SYNERGOSD_PATH, "--listen", address, "--models-dir", *dir_}, *dir_);
    EXPECT_EQ(r.code, 2) << address << "\n" << r.Describe();
    EXPECT_TRUE(Has(r.err, "listen")) << r.Describe();
    EXPECT_TRUE(Has(r.err, "--insecure")) << r.Describe();
  }
  // Bad TLS settings are configuration errors naming the field.
  Outcome r =
      RunProgram({SYNERGOSD_PATH, "--tls-cert", File("missing.pem"), "--tls-key", File("server.key")}, *dir_);
  EXPECT_EQ(r.code, 2) << r.Describe();
  EXPECT_TRUE(Has(r.err, "tls.cert_file")) << r.Describe();
  r = RunProgram({SYNERGOSD_PATH, "--tls-cert", File("server.pem"), "--tls-key", File("server.key"),
                  "--require-client-cert"},
                 *dir_);
  EXPECT_EQ(r.code, 2) << r.Describe();
  EXPECT_TRUE(Has(r.err, "tls.client_ca_file")) << r.Describe();
  r = RunProgram({SYNERGOSD_PATH, "--tls-key", File("server.key")}, *dir_);
  EXPECT_EQ(r.code, 2) << r.Describe();
  EXPECT_TRUE(Has(r.err, "tls.cert_file")) << r.Describe();

  // With --insecure the server starts on every interface in plaintext (reached over loopback).
  test::ServerProcess insecure(*dir_, {"--insecure", "--workers", "1"},
                               test::ServerOptions{"0.0.0.0:0", nullptr, ""});
  EXPECT_TRUE(Call(insecure.address(), grpc::InsecureChannelCredentials()).ok());
  r = Cli({"--server", insecure.address(), "scene", "version"});
  EXPECT_EQ(r.code, 0) << r.Describe();
  EXPECT_EQ(insecure.Stop(), 0);
}

}  // namespace
}  // namespace synergos
