#include "formation/dds/security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <memory>

namespace formation::dds {

namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// The newest OpenSSL error of this thread, as text ("" if none).
std::string openssl_error() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return {};
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

std::string readable(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw SecurityError(path.string() + ": " + what + " not found" +
                        " (deploy/keystore.sh makes the keystore; see docs/security.md)");
  std::ifstream in(path);
  if (!in) throw SecurityError(path.string() + ": " + what + " is not readable");
  return fs::absolute(path).lexically_normal().string();
}

Bio open_file(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw SecurityError(path + ": cannot open (" + openssl_error() + ")");
  return bio;
}

Cert read_certificate(const std::string& path) {
  Bio bio = open_file(path);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) throw SecurityError(path + ": not a PEM certificate (" + openssl_error() + ")");
  return cert;
}

std::string time_text(const ASN1_TIME* t) {
  Bio mem(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(mem.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

std::string common_name(X509* cert) {
  char cn[256] = {0};
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, cn, sizeof cn) < 0) return {};
  return cn;
}

// Checks `cert` against the CA in `store`: expired, not yet valid, or not
// the CA's, each said as such.
void verify_certificate(X509_STORE* store, X509* cert, const std::string& path, const std::string& ca_path) {
  StoreContext ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store, cert, nullptr) != 1)
    throw SecurityError("cannot check " + path + " (" + openssl_error() + ")");
  if (X509_verify_cert(ctx.get()) == 1) return;
  const int error = X509_STORE_CTX_get_error(ctx.get());
  if (error == X509_V_ERR_CERT_HAS_EXPIRED)
    throw SecurityError(path + ": the certificate expired on " + time_text(X509_get0_notAfter(cert)) +
                        " (reissue it: deploy/keystore.sh issue)");
  if (error == X509_V_ERR_CERT_NOT_YET_VALID)
    throw SecurityError(path + ": the certificate is not valid before " + time_text(X509_get0_notBefore(cert)) +
                        " (is this machine's clock right?)");
  throw SecurityError(path + ": the certificate was not issued by the keystore's CA " + ca_path + " (" +
                      X509_verify_cert_error_string(error) + ")");
}

// The content of a document signed by the CA (S/MIME, as keystore.sh and
// Fast DDS make and read them); throws if the signature does not verify.
std::string signed_content(X509_STORE* store, const std::string& path, const std::string& what) {
  Bio in = open_file(path);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) throw SecurityError(path + ": the " + what + " is not an S/MIME signed document (" + openssl_error() + ")");
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content.get(), out.get(), PKCS7_TEXT) != 1)
    throw SecurityError(path + ": the " + what +
                        "'s signature does not verify: changed after signing, or signed by another CA (" +
                        openssl_error() + ")");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

}  // namespace

Credentials load_credentials(const std::string& keystore, const std::string& participant) {
  std::error_code ec;
  if (!fs::is_directory(keystore, ec))
    throw SecurityError(keystore + ": no keystore directory (deploy/keystore.sh create makes one)");
  const fs::path dir(keystore), own = dir / participant;
  Credentials c;
  c.ca = readable(dir / "ca.pem", "the CA certificate");
  c.governance = readable(dir / "governance.p7s", "the signed governance");
  c.certificate = readable(own / "cert.pem", "the identity certificate of " + participant);
  c.private_key = readable(own / "key.pem", "the private key of " + participant);
  c.permissions = readable(own / "permissions.p7s", "the signed permissions of " + participant);

  Store store(X509_STORE_new());
  const Cert ca = read_certificate(c.ca);
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1)
    throw SecurityError(c.ca + ": cannot use as a CA (" + openssl_error() + ")");

  const Cert cert = read_certificate(c.certificate);
  verify_certificate(store.get(), cert.get(), c.certificate, c.ca);
  if (common_name(cert.get()) != participant)
    throw SecurityError(c.certificate + ": the certificate is " + common_name(cert.get()) + "'s, not " + participant + "'s");
  {
    Bio bio = open_file(c.private_key);
    Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) throw SecurityError(c.private_key + ": not a PEM private key (" + openssl_error() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      throw SecurityError(c.private_key + ": the key does not belong to the certificate " + c.certificate);
  }
  signed_content(store.get(), c.governance, "governance");
  const std::string permissions = signed_content(store.get(), c.permissions, "permissions");
  if (permissions.find(",CN=" + participant + "</subject_name>") == std::string::npos)
    throw SecurityError(c.permissions + ": the permissions grant nothing to " + participant);
  return c;
}

bool load_security_option(const std::string& keystore, const std::string& participant,
                          std::optional<Credentials>& credentials) {
  if (keystore.empty()) return true;
  try {
    credentials = load_credentials(keystore, participant);
    return true;
  } catch (const SecurityError& e) {
    spdlog::error("--security: {}", e.what());
    return false;
  }
}

void enable_security(const Credentials& c, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& p = qos.properties().properties();
  // Fast DDS strips "file://": an absolute path stays one.
  const auto file = [](const std::string& path) { return "file://" + path; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(c.ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(c.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(c.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(c.ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(c.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(c.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // Seven or more participants start at once and handshake pairwise; a
  // request that arrives before its receiver discovered the sender is
  // dropped, so keep resending (for about 30 s) rather than give up.
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.max_handshake_requests", "30");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.initial_handshake_resend_period", "250");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.handshake_resend_period_gain", "1.1");
}

}  // namespace formation::dds
