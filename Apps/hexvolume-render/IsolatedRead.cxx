#include "IsolatedRead.h"

#include "Messages.h"

#include "vtkCharArray.h"
#include "vtkNew.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkUnstructuredGridWriter.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#ifndef _WIN32
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#endif
#ifdef __linux__
#include <sys/prctl.h>
#endif

// AddressSanitizer reserves terabytes of address space for its shadow memory, so the
// reading process's address-space limit is left off in such builds.
#if defined(__SANITIZE_ADDRESS__)
#define HEXVOLUME_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HEXVOLUME_ADDRESS_SANITIZER 1
#endif
#endif

#ifndef _WIN32
namespace
{
using hexvolume::InputError;
using hexvolume::RenderError;
using Message = vtkHexVolumeRenderOutputWindow::Message;

// The child's answer, in this order: a tag ('G' grid, 'E' error), the messages it
// recorded (kind, text), the point and cell counts (grid only: what the parent must
// get back), then the payload (the grid in VTK's legacy binary format, or the error's
// line). Sizes are native 64-bit integers: both ends are this program on this machine.
class Answer
{
public:
  void PutByte(char c) { this->Bytes.push_back(c); }
  void PutSize(std::uint64_t n)
  {
    char b[sizeof(n)];
    std::memcpy(b, &n, sizeof(n));
    this->Bytes.append(b, sizeof(n));
  }
  void PutText(const std::string& s)
  {
    this->PutSize(s.size());
    this->Bytes.append(s);
  }
  void PutMessages(const std::vector<Message>& messages)
  {
    this->PutSize(messages.size());
    for (const Message& m : messages)
    {
      this->PutByte(m.Type == vtkHexVolumeRenderOutputWindow::Kind::Error ? 'e' : 'w');
      this->PutText(m.Text);
    }
  }
  const std::string& GetBytes() const { return this->Bytes; }

private:
  std::string Bytes;
};

// Reads what Answer wrote; any inconsistency is a truncated or garbled answer.
class AnswerReader
{
public:
  explicit AnswerReader(const std::string& bytes)
    : Bytes(bytes)
  {
  }
  bool GetByte(char& c)
  {
    if (this->At >= this->Bytes.size())
    {
      return false;
    }
    c = this->Bytes[this->At++];
    return true;
  }
  bool GetSize(std::uint64_t& n)
  {
    if (this->Bytes.size() - this->At < sizeof(n))
    {
      return false;
    }
    std::memcpy(&n, this->Bytes.data() + this->At, sizeof(n));
    this->At += sizeof(n);
    return true;
  }
  // A view of the next n bytes.
  bool GetSpan(const char*& data, std::uint64_t& n)
  {
    if (!this->GetSize(n) || this->Bytes.size() - this->At < n)
    {
      return false;
    }
    data = this->Bytes.data() + this->At;
    this->At += n;
    return true;
  }
  bool GetText(std::string& s)
  {
    const char* data = nullptr;
    std::uint64_t n = 0;
    if (!this->GetSpan(data, n))
    {
      return false;
    }
    s.assign(data, n);
    return true;
  }
  bool GetMessages(std::vector<Message>& messages)
  {
    std::uint64_t count = 0;
    if (!this->GetSize(count))
    {
      return false;
    }
    for (std::uint64_t i = 0; i < count; ++i)
    {
      char kind = 0;
      Message m;
      if (!this->GetByte(kind) || !this->GetText(m.Text))
      {
        return false;
      }
      m.Type = kind == 'e' ? vtkHexVolumeRenderOutputWindow::Kind::Error : vtkHexVolumeRenderOutputWindow::Kind::Warning;
      messages.push_back(m);
    }
    return true;
  }

private:
  const std::string& Bytes;
  std::size_t At = 0;
};

/**
 * What the reading process may use. A corrupt count makes a reader allocate and loop
 * for as long as the count says (found by fuzzing: a netCDF dimension or an XML block
 * count of 2^31 took the reader past 16 GB and minutes), so the child gets a budget
 * that no sound file of its size needs: CPU time a minute plus a second per megabyte
 * (the readers go at tens of megabytes a second), address space 4 GiB or 256 times the
 * file (compressed data expanded, the copy that merges blocks, the copy sent back),
 * never more than the machine's memory. Past it, an allocation fails (the reader
 * reports it, or throws) or the CPU limit's signal ends the child.
 */
struct Budget
{
  rlim_t CPUSeconds = 60;
  rlim_t AddressSpace = 0; // 0: no limit

  explicit Budget(const std::string& path)
  {
    struct stat st;
    const double bytes = stat(path.c_str(), &st) == 0 ? static_cast<double>(st.st_size) : 0.0;
    this->CPUSeconds = static_cast<rlim_t>(60.0 + bytes / 1e6);
#ifndef HEXVOLUME_ADDRESS_SANITIZER
    const double floor = 4.0 * 1024 * 1024 * 1024;
    double limit = std::max(floor, 256.0 * bytes);
    const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
    if (pages > 0 && pageSize > 0)
    {
      limit = std::min(limit, static_cast<double>(pages) * static_cast<double>(pageSize));
    }
    this->AddressSpace = static_cast<rlim_t>(limit);
#endif
  }

  void Apply() const
  {
    // The soft limit's SIGXCPU ends the child; the hard one is the kernel's backstop.
    const struct rlimit cpu = { this->CPUSeconds, this->CPUSeconds + 5 };
    setrlimit(RLIMIT_CPU, &cpu);
    if (this->AddressSpace > 0)
    {
      const struct rlimit as = { this->AddressSpace, this->AddressSpace };
      setrlimit(RLIMIT_AS, &as);
    }
  }
};

bool WriteAll(int fd, const char* data, std::size_t n)
{
  while (n > 0)
  {
    const ssize_t written = write(fd, data, n);
    if (written < 0 && errno == EINTR)
    {
      continue;
    }
    if (written <= 0)
    {
      return false;
    }
    data += written;
    n -= static_cast<std::size_t>(written);
  }
  return true;
}

bool ReadAll(int fd, std::string& bytes)
{
  char buffer[1 << 16];
  for (;;)
  {
    const ssize_t got = read(fd, buffer, sizeof(buffer));
    if (got < 0 && errno == EINTR)
    {
      continue;
    }
    if (got < 0)
    {
      return false;
    }
    if (got == 0)
    {
      return true;
    }
    bytes.append(buffer, static_cast<std::size_t>(got));
  }
}

// The child: read, answer, and leave without running the parent's exit handlers or
// destructors (they belong to the parent's state, copied at fork).
[[noreturn]] void ReadAndAnswer(int fd, const std::string& path,
  const std::function<vtkSmartPointer<vtkUnstructuredGrid>()>& read,
  vtkHexVolumeRenderOutputWindow* messages)
{
  Answer answer;
  std::string payload;
  try
  {
    vtkSmartPointer<vtkUnstructuredGrid> grid = read();
    vtkNew<vtkUnstructuredGridWriter> writer;
    writer->SetInputData(grid);
    writer->SetFileTypeToBinary();
    writer->WriteToOutputStringOn();
    if (!writer->Write())
    {
      throw RenderError("cannot pass the mesh of '" + path + "' on from the reading process");
    }
    payload = writer->GetOutputStdString();
    answer.PutByte('G');
    answer.PutMessages(messages->TakeMessages());
    answer.PutSize(static_cast<std::uint64_t>(grid->GetNumberOfPoints()));
    answer.PutSize(static_cast<std::uint64_t>(grid->GetNumberOfCells()));
  }
  catch (const std::exception& e)
  {
    // An InputError is already the line; anything else thrown by a reader (a count so
    // large that its allocation fails, say) is the file's fault just the same.
    std::string line = e.what();
    if (!dynamic_cast<const InputError*>(&e) && !dynamic_cast<const RenderError*>(&e))
    {
      line = "cannot read '" + path + "': " +
        (dynamic_cast<const std::bad_alloc*>(&e) ? std::string("out of memory") : line);
    }
    answer.PutByte(dynamic_cast<const RenderError*>(&e) ? 'R' : 'E');
    answer.PutMessages(messages->TakeMessages());
    payload = line;
  }
  Answer size;
  size.PutSize(payload.size());
  const bool sent = WriteAll(fd, answer.GetBytes().data(), answer.GetBytes().size()) &&
    WriteAll(fd, size.GetBytes().data(), size.GetBytes().size()) &&
    WriteAll(fd, payload.data(), payload.size());
  close(fd);
  _exit(sent ? 0 : 1);
}
}
#endif

vtkSmartPointer<vtkUnstructuredGrid> hexvolume::ReadInChildProcess(const std::string& path,
  const std::function<vtkSmartPointer<vtkUnstructuredGrid>()>& read,
  vtkHexVolumeRenderOutputWindow* messages)
{
#ifdef _WIN32
  (void)path;
  (void)messages;
  return read();
#else
  int fds[2];
  if (pipe(fds) != 0)
  {
    throw RenderError("cannot read '" + path + "': no pipe for the reading process (" + std::strerror(errno) + ")");
  }
  // Whatever is buffered would be written twice, by both processes.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const Budget budget(path);
  const pid_t parent = getpid();
  const pid_t child = fork();
  if (child < 0)
  {
    const int error = errno;
    close(fds[0]);
    close(fds[1]);
    throw RenderError("cannot read '" + path + "': no reading process (" + std::strerror(error) + ")");
  }
  if (child == 0)
  {
    close(fds[0]);
    // A reader's abort is the parent's one line ("the reader crashed"), not the child's.
    hexvolume::ResetAbortReport();
#ifdef __linux__
    // A parent killed (a timeout, ^C) takes the reader with it.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
    {
      _exit(1);
    }
#else
    (void)parent;
#endif
    budget.Apply();
    ReadAndAnswer(fds[1], path, read, messages);
  }
  close(fds[1]);
  std::string bytes;
  const bool received = ReadAll(fds[0], bytes);
  close(fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
  {
    if (errno != EINTR)
    {
      throw RenderError("cannot read '" + path + "': lost the reading process (" + std::strerror(errno) + ")");
    }
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU)
  {
    throw InputError("cannot read '" + path + "': the reader ran past its " + std::to_string(budget.CPUSeconds) +
      " s of CPU time (signal " + std::to_string(WTERMSIG(status)) + ")");
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
  {
    // The CPU limit's backstop, the kernel out of memory, or a user.
    throw InputError("cannot read '" + path + "': the reader was killed (signal 9)");
  }
  if (WIFSIGNALED(status))
  {
    throw InputError("cannot read '" + path + "': the reader crashed (signal " + std::to_string(WTERMSIG(status)) + ")");
  }
  AnswerReader answer(bytes);
  char tag = 0;
  std::vector<Message> recorded;
  if (!received || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !answer.GetByte(tag) ||
    !answer.GetMessages(recorded))
  {
    throw InputError("cannot read '" + path + "': the reader ended without an answer (exit status " +
      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
  for (const Message& m : recorded)
  {
    messages->Record(m);
  }
  std::uint64_t points = 0, cells = 0;
  if (tag == 'G' && (!answer.GetSize(points) || !answer.GetSize(cells)))
  {
    tag = 0;
  }
  const char* payload = nullptr;
  std::uint64_t length = 0;
  if (!answer.GetSpan(payload, length))
  {
    tag = 0;
  }
  switch (tag)
  {
    case 'E':
      throw InputError(std::string(payload, length));
    case 'R':
      throw RenderError(std::string(payload, length));
    case 'G':
      break;
    default:
      throw RenderError("cannot read '" + path + "': the reading process's answer is garbled");
  }
  // The payload stays in `bytes`; the reader gets a view of it, not a copy.
  vtkNew<vtkCharArray> view;
  view->SetArray(const_cast<char*>(payload), static_cast<vtkIdType>(length), 1);
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->ReadFromInputStringOn();
  reader->SetInputArray(view);
  reader->ReadAllScalarsOn();
  reader->ReadAllVectorsOn();
  reader->ReadAllNormalsOn();
  reader->ReadAllTensorsOn();
  reader->ReadAllColorScalarsOn();
  reader->ReadAllTCoordsOn();
  reader->ReadAllFieldsOn();
  reader->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  const std::string error = messages->TakeError();
  if (!error.empty() || static_cast<std::uint64_t>(grid->GetNumberOfPoints()) != points ||
    static_cast<std::uint64_t>(grid->GetNumberOfCells()) != cells)
  {
    throw RenderError("cannot read '" + path + "': the mesh did not come back whole from the reading process" +
      (error.empty() ? std::string() : " (" + error + ")"));
  }
  return grid;
#endif
}
