// The Computed layout (issue 28): on an image of at least BlockDrawMinimumVertices vertices
// whose scalars are read in place, the set-up stores no rho; every reader computes rho's
// float from the scalar through the transfer function, and port 1's Density is an array
// that does the same when read (MetropolisComputedDensity.h). Specified here:
//  - it is built where the points will be drawn by blocks, and then the points are those
//    of the stored floats, bit for bit, whatever draws them on that set-up (by blocks, by
//    mass, the chains): the same image with its scalars in a structure-of-arrays float
//    array takes the stored FloatPairs layout, whose floats are the same;
//  - port 1's Density reads as the stored floats through every route VTK and ParaView take
//    (values, range cache, copies, raw memory, an array iterator, a writer, a filter
//    building its own output from it), costs no memory a vertex until raw memory is asked
//    for, refuses writes with an error, and changes nothing in the input;
//  - the support mask from it is the stored floats' mask.
#include "BlockTestData.h"
#include "MetropolisComputedDensity.h"
#include "MetropolisSupportMask.h"
#include "SamplerTestData.h"

#include <vtkDataArrayRange.h>
#include <vtkExtractVOI.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSOADataArrayTemplate.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <gtest/gtest.h>

#include <cstring>
#include <string>

using namespace blocktest;
using metropolis::sampler::ComputedDensityArray;

namespace
{
std::string StorageOf(vtkDataObject* data)
{
  auto* a = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("DensityStorage"));
  return a ? a->GetValue(0) : "";
}

/// A copy of `image` with its scalars "s" in a structure-of-arrays array of the same type:
/// the same values, read as float pairs (stored rho) instead of in place.
template<class T>
vtkSmartPointer<vtkImageData> StructureOfArraysCopy(vtkImageData* image)
{
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->CopyStructure(image);
  vtkDataArray* s = image->GetPointData()->GetArray("s");
  vtkNew<vtkSOADataArrayTemplate<T>> soa;
  soa->SetName("s");
  soa->SetNumberOfTuples(s->GetNumberOfTuples());
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    soa->SetValue(i, static_cast<T>(s->GetComponent(i, 0)));
  }
  copy->GetPointData()->SetScalars(soa);
  return copy;
}

vtkSmartPointer<vtkImageData> StructureOfArraysCopy(vtkImageData* image)
{
  return StructureOfArraysCopy<float>(image);
}

/// FloatImage(d) as 8-bit scalars (255 s), in place.
vtkSmartPointer<vtkImageData> ByteImage(int d)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(d);
  vtkDataArray* s = image->GetPointData()->GetArray("s");
  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->SetName("s");
  bytes->SetNumberOfTuples(s->GetNumberOfTuples());
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    bytes->SetValue(i, static_cast<unsigned char>(255.0 * s->GetComponent(i, 0)));
  }
  image->GetPointData()->SetScalars(bytes);
  return image;
}

/// A funnel over the 8-bit range.
vtkSmartPointer<vtkPiecewiseFunction> ByteFunnel()
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  f->AddPoint(0.0, 0.0);
  f->AddPoint(100.0, 0.0);
  f->AddPoint(230.0, 1.0);
  return f;
}

/// Every value of a and b equal (as doubles from their floats), tuple for tuple.
void ExpectSameValues(vtkDataArray* a, vtkDataArray* b, const std::string& what)
{
  ASSERT_NE(a, nullptr) << what;
  ASSERT_NE(b, nullptr) << what;
  ASSERT_EQ(a->GetNumberOfTuples(), b->GetNumberOfTuples()) << what;
  ASSERT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents()) << what;
  for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      ASSERT_EQ(a->GetComponent(t, c), b->GetComponent(t, c)) << what << " tuple " << t;
    }
  }
}

/// A sampler of `image` with BlockDrawMinimumVertices 0 (so that its scalars in place take
/// the Computed layout) and `method` (0 Independent, 1 Independent with normals: by mass,
/// 2 Metropolis, 3 Automatic).
void ConfigureMethod(vtkMetropolisPointSampler* sampler, vtkImageData* image, int method)
{
  Configure(sampler, image);
  sampler->SetBlockDrawMinimumVertices(0);
  sampler->SetNumberOfPoints(20000);
  if (method == 2)
  {
    sampler->SetSamplingMethodToMetropolis();
  }
  else if (method == 3)
  {
    sampler->SetSamplingMethodToAutomatic();
  }
  else
  {
    sampler->SetSamplingMethodToIndependent();
    sampler->SetGenerateNormals(method == 1);
  }
}
/// FloatImage(d) drawn by blocks twice: its scalars in place (Computed) and in a
/// structure-of-arrays copy (stored floats); port 1 of each.
struct ComputedAndStored
{
  explicit ComputedAndStored(int d)
    : ComputedAndStored(FloatImage(d))
  {
  }
  explicit ComputedAndStored(vtkSmartPointer<vtkImageData> image)
    : Image(image)
    , Soa(StructureOfArraysCopy(Image))
  {
    ConfigureMethod(this->Computed, this->Image, 0);
    ConfigureMethod(this->Stored, this->Soa, 0);
    this->Computed->Update();
    this->Stored->Update();
  }
  vtkDataSet* ComputedField() const
  {
    return vtkDataSet::SafeDownCast(this->Computed->GetOutputDataObject(1));
  }
  vtkDataSet* StoredField() const
  {
    return vtkDataSet::SafeDownCast(this->Stored->GetOutputDataObject(1));
  }
  vtkSmartPointer<vtkImageData> Image, Soa;
  vtkNew<vtkMetropolisPointSampler> Computed, Stored;
};
} // namespace

TEST(ComputedDensity, TheSamePointsAsTheStoredFloats)
{
  const char* names[] = {
    "Independent (by blocks)", "Independent with normals (by mass)", "Metropolis", "Automatic"
  };
  for (int run = 0; run < 8; ++run)
  {
    const int method = run % 4;
    const bool bytes = run >= 4; // 8-bit scalars, rho through another function
    vtkSmartPointer<vtkImageData> image = bytes ? ByteImage(15) : FloatImage(15);
    vtkSmartPointer<vtkImageData> soa =
      bytes ? StructureOfArraysCopy<unsigned char>(image) : StructureOfArraysCopy(image);
    const std::string name = std::string(names[method]) + (bytes ? ", 8-bit" : ", float");
    vtkNew<vtkMetropolisPointSampler> computed, stored;
    // The Computed layout is built for the draws by blocks; a method that then draws
    // otherwise keeps that set-up (the chains and the draws by mass read it too).
    ConfigureMethod(computed, image, 0);
    if (bytes)
    {
      computed->SetTransferFunction(ByteFunnel());
    }
    computed->Update();
    ConfigureMethod(computed, image, method);
    ConfigureMethod(stored, soa, method);
    if (bytes)
    {
      computed->SetTransferFunction(ByteFunnel());
      stored->SetTransferFunction(ByteFunnel());
    }
    computed->Update();
    stored->Update();
    vtkPolyData* a = computed->GetOutput();
    vtkPolyData* b = stored->GetOutput();
    EXPECT_EQ(StorageOf(a), "Computed") << name;
    EXPECT_EQ(StorageOf(b), "FloatPairs") << name;
    ASSERT_EQ(a->GetNumberOfPoints(), 20000) << name;
    ExpectSameValues(a->GetPoints()->GetData(), b->GetPoints()->GetData(), name + " points");
    for (int i = 0; i < b->GetPointData()->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* array = b->GetPointData()->GetArray(i);
      ASSERT_NE(array, nullptr);
      ExpectSameValues(
        a->GetPointData()->GetArray(array->GetName()), array, name + " " + array->GetName());
    }
    EXPECT_EQ(FieldValue(a, "TotalMass"), FieldValue(b, "TotalMass")) << name;
    EXPECT_EQ(FieldValue(a, "AcceptanceRate"), FieldValue(b, "AcceptanceRate")) << name;
    ExpectSameValues(vtkDataSet::SafeDownCast(computed->GetOutputDataObject(1))
                       ->GetPointData()
                       ->GetArray("Density"),
      vtkDataSet::SafeDownCast(stored->GetOutputDataObject(1))->GetPointData()->GetArray("Density"),
      name + " port 1");
  }
}

// Built only where the points will be drawn by blocks: the chains, the draws by mass and
// a volume below BlockDrawMinimumVertices store rho's floats.
TEST(ComputedDensity, OnlyWhereTheDrawsAreByBlocks)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(11);
  for (int method = 0; method < 4; ++method)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    ConfigureMethod(sampler, image, method);
    sampler->Update();
    EXPECT_EQ(StorageOf(sampler->GetOutput()), method == 0 || method == 3 ? "Computed" : "InPlace")
      << method;
  }
  vtkNew<vtkMetropolisPointSampler> small;
  ConfigureMethod(small, image, 0);
  small->SetBlockDrawMinimumVertices(11 * 11 * 11 + 1);
  small->Update();
  EXPECT_EQ(StorageOf(small->GetOutput()), "InPlace");
  EXPECT_NE(
    vtkFloatArray::SafeDownCast(
      vtkDataSet::SafeDownCast(small->GetOutputDataObject(1))->GetPointData()->GetArray("Density")),
    nullptr);
}

// Where rho leaves a normal float's range (a transfer function of values about 1e-41 on
// part of the scalars) or a scalar is not finite, the Computed layout does not hold: the
// set-up's one pass that builds the blocks also finds that (stop 42; before, a pass of its
// own did), and the set-up takes the exact double pairs instead, with the same points as
// the structure-of-arrays copy that takes them directly.
TEST(ComputedDensity, NotWhereRhoLeavesAFloatOrAScalarIsNotFinite)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(11);
  vtkNew<vtkPiecewiseFunction> tiny;
  tiny->AddPoint(0.0, 0.0);
  tiny->AddPoint(0.5, 1e-41); // below the smallest normal float (1.2e-38), not zero
  tiny->AddPoint(0.9, 1.0);
  vtkSmartPointer<vtkImageData> soa = StructureOfArraysCopy<float>(image);
  vtkNew<vtkMetropolisPointSampler> inPlace, copied;
  ConfigureMethod(inPlace, image, 0);
  ConfigureMethod(copied, soa, 0);
  inPlace->SetTransferFunction(tiny);
  copied->SetTransferFunction(tiny);
  inPlace->Update();
  copied->Update();
  EXPECT_EQ(StorageOf(inPlace->GetOutput()), "DoublePairs");
  EXPECT_EQ(StorageOf(copied->GetOutput()), "DoublePairs");
  EXPECT_GT(inPlace->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_TRUE(SamePoints(inPlace->GetOutput(), copied->GetOutput()));
  EXPECT_EQ(
    ComputedDensityArray::SafeDownCast(vtkDataSet::SafeDownCast(inPlace->GetOutputDataObject(1))
                                         ->GetPointData()
                                         ->GetArray("Density")),
    nullptr);

  // A NaN scalar: copied with rho 0 there (and a warning), not Computed; the same points
  // as the copy's.
  vtkSmartPointer<vtkImageData> nan = FloatImage(11);
  vtkFloatArray::SafeDownCast(nan->GetPointData()->GetArray("s"))->SetValue(100, std::nanf(""));
  vtkSmartPointer<vtkImageData> nanSoa = StructureOfArraysCopy<float>(nan);
  vtkNew<vtkMetropolisPointSampler> nanInPlace, nanCopied;
  ConfigureMethod(nanInPlace, nan, 0);
  ConfigureMethod(nanCopied, nanSoa, 0);
  testdata::ErrorCatcher warnings(nanInPlace);
  testdata::ErrorCatcher copyWarnings(nanCopied);
  nanInPlace->Update();
  nanCopied->Update();
  EXPECT_NE(StorageOf(nanInPlace->GetOutput()), "Computed");
  EXPECT_NE(StorageOf(nanInPlace->GetOutput()), "");
  EXPECT_NE(warnings.Messages.find("non-finite"), std::string::npos) << warnings.Messages;
  EXPECT_TRUE(SamePoints(nanInPlace->GetOutput(), nanCopied->GetOutput()));
}

TEST(ComputedDensity, Port1DensityReadsAsTheStoredFloats)
{
  ComputedAndStored run(13);
  vtkImageData* image = run.Image;
  vtkMetropolisPointSampler* computed = run.Computed;
  vtkMetropolisPointSampler* stored = run.Stored;
  auto* field = vtkImageData::SafeDownCast(run.ComputedField());
  vtkDataSet* storedField = run.StoredField();
  vtkDataArray* density = field->GetPointData()->GetArray("Density");
  auto* floats = vtkFloatArray::SafeDownCast(storedField->GetPointData()->GetArray("Density"));
  ASSERT_NE(floats, nullptr);
  auto* lazy = ComputedDensityArray::SafeDownCast(density);
  ASSERT_NE(lazy, nullptr);
  EXPECT_EQ(std::string(density->GetClassName()), "vtkMetropolisComputedDensity");
  EXPECT_EQ(density->GetDataType(), VTK_FLOAT);
  const vtkIdType n = floats->GetNumberOfTuples();
  ASSERT_EQ(density->GetNumberOfTuples(), n);
  // No memory a vertex until raw memory is asked for.
  EXPECT_LE(density->GetActualMemorySize(), 1u);
  EXPECT_GE(floats->GetActualMemorySize(), static_cast<unsigned long>(4 * n / 1024));
  // The values, through the API's routes.
  double tuple = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    density->GetTuple(i, &tuple);
    ASSERT_EQ(tuple, static_cast<double>(floats->GetValue(i))) << i;
    ASSERT_EQ(lazy->GetValue(i), floats->GetValue(i)) << i;
  }
  // The range from the set-up's pass, in VTK's range cache, and what VTK computes.
  double cached[2];
  density->GetRange(cached, 0);
  double low = floats->GetValue(0), high = low;
  for (vtkIdType i = 0; i < n; ++i)
  {
    low = std::min(low, static_cast<double>(floats->GetValue(i)));
    high = std::max(high, static_cast<double>(floats->GetValue(i)));
  }
  EXPECT_EQ(cached[0], low);
  EXPECT_EQ(cached[1], high);
  // A copy, and a new instance (what a filter building its own output makes): float arrays.
  vtkNew<vtkFloatArray> deep;
  deep->DeepCopy(density);
  ExpectSameValues(deep, floats, "DeepCopy");
  vtkSmartPointer<vtkDataArray> instance = vtk::TakeSmartPointer(density->NewInstance());
  EXPECT_NE(vtkFloatArray::SafeDownCast(instance), nullptr);
  instance->SetNumberOfTuples(3);
  instance->SetComponent(2, 0, 7.0);
  EXPECT_EQ(instance->GetComponent(2, 0), 7.0);
  // A filter that copies port 1's point data into its own output (vtkExtractVOI).
  vtkNew<vtkExtractVOI> voi;
  voi->SetInputData(field);
  voi->SetVOI(2, 9, 1, 12, 0, 5);
  voi->Update();
  vtkDataArray* extracted = voi->GetOutput()->GetPointData()->GetArray("Density");
  ASSERT_NE(vtkFloatArray::SafeDownCast(extracted), nullptr);
  ASSERT_EQ(extracted->GetNumberOfTuples(), 8 * 12 * 6);
  vtkIdType e = 0;
  for (int k = 0; k <= 5; ++k)
    for (int j = 1; j <= 12; ++j)
      for (int i = 2; i <= 9; ++i, ++e)
      {
        ASSERT_EQ(extracted->GetComponent(e, 0), floats->GetValue(i + 13 * (j + 13 * k))) << e;
      }
  EXPECT_TRUE(lazy->Computes()); // all of that read it as it is
  EXPECT_LE(density->GetActualMemorySize(), 1u);
  // A writer, read back.
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(field);
  writer->WriteToOutputStringOn();
  writer->SetDataModeToBinary();
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->ReadFromInputStringOn();
  reader->SetInputString(writer->GetOutputString());
  reader->Update();
  ExpectSameValues(reader->GetOutput()->GetPointData()->GetArray("Density"), floats, "written");
  // Raw memory: floats of its own, made once and kept with the array.
  const auto* raw = static_cast<const float*>(density->GetVoidPointer(0));
  ASSERT_NE(raw, nullptr);
  EXPECT_FALSE(lazy->Computes());
  EXPECT_EQ(density->GetVoidPointer(0), raw);
  EXPECT_EQ(
    std::memcmp(raw, floats->GetPointer(0), sizeof(float) * static_cast<std::size_t>(n)), 0);
  EXPECT_GE(density->GetActualMemorySize(), static_cast<unsigned long>(4 * n / 1024));
  ExpectSameValues(density, floats, "its own floats");
  // Then it is a plain float array: writes and resizes take, without an error; the
  // sampler (which reads the scalars) and the input are not affected.
  {
    testdata::ErrorCatcher errors(density);
    density->SetComponent(5, 0, 123.0);
    lazy->SetValue(6, 1.0f);
    density->InsertNextTuple1(0.25);
    EXPECT_EQ(errors.Errors, 0) << errors.Messages;
  }
  EXPECT_EQ(density->GetNumberOfTuples(), n + 1);
  EXPECT_EQ(lazy->GetValue(5), 123.0f);
  EXPECT_EQ(lazy->GetValue(6), 1.0f);
  EXPECT_EQ(lazy->GetValue(n), 0.25f);
  EXPECT_EQ(lazy->GetValue(7), floats->GetValue(7));
  vtkSmartPointer<vtkImageData> fresh = FloatImage(13);
  ExpectSameValues(
    image->GetPointData()->GetArray("s"), fresh->GetPointData()->GetArray("s"), "the input");
  computed->SetSeed(9);
  stored->SetSeed(9);
  computed->Update();
  stored->Update();
  ExpectSameValues(computed->GetOutput()->GetPoints()->GetData(),
    stored->GetOutput()->GetPoints()->GetData(),
    "points after port 1 was written");
  // A computed array that is cleared lets go of the input without computing anything.
  vtkNew<vtkMetropolisPointSampler> other;
  ConfigureMethod(other, image, 0);
  other->Update();
  auto* again = ComputedDensityArray::SafeDownCast(
    vtkDataSet::SafeDownCast(other->GetOutputDataObject(1))->GetPointData()->GetArray("Density"));
  ASSERT_NE(again, nullptr);
  ASSERT_TRUE(again->Computes());
  again->Initialize();
  EXPECT_EQ(again->GetNumberOfTuples(), 0);
  EXPECT_LE(again->GetActualMemorySize(), 1u);
}

namespace
{
void ExpectSameMask(vtkDataSet* a, vtkDataSet* b, int threads, const std::string& what)
{
  const metropolis::SupportFlags ma = metropolis::SupportMask(a, threads);
  const metropolis::SupportFlags mb = metropolis::SupportMask(b, threads);
  ASSERT_TRUE(ma.Ok && mb.Ok) << ma.Error << mb.Error;
  ASSERT_EQ(ma.Values.size(), mb.Values.size()) << what;
  ASSERT_EQ(ma.Values.WordCount(), mb.Values.WordCount()) << what;
  const std::int64_t set = mb.Values.CountSet(threads);
  EXPECT_GT(set, 0) << what;
  EXPECT_LT(set, a->GetNumberOfCells()) << what; // holes: the test can tell a wrong mask
  for (std::size_t w = 0; w < ma.Values.WordCount(); ++w)
  {
    ASSERT_EQ(ma.Values.WordAt(w), mb.Values.WordAt(w)) << what << " word " << w;
  }
}
} // namespace

/// d^3 points whose scalars are positive under Funnel() at one vertex in ten, at random:
/// many cells have a single positive corner (any of the eight), so that a mask that misses a
/// corner misses cells.
vtkSmartPointer<vtkImageData> SparseImage(int d)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(d);
  vtkDataArray* s = image->GetPointData()->GetArray("s");
  metropolis::RandomStream rng(12);
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    s->SetComponent(i, 0, 0.4 / 0.9 * rng.Uniform()); // > 0.4 with probability 0.1
  }
  return image;
}

// The mask of port 1's computed Density: the cell bits the set-up found in its pass over
// rho (the draws by blocks), and computed from the scalars for an array without them, both
// equal to the stored floats' mask. 17^3 (a row of cells in one word), 70^3 (rows of 69
// cells over two words, nine blocks a row: rows of different blocks' threads meet inside
// words), and 70^3 with sparse positive vertices (cells with one positive corner).
TEST(ComputedDensity, TheSupportMaskOfTheStoredFloats)
{
  // The funnel is zero over part of each image, so that the mask has holes.
  for (int d : { 17, 70, -70 })
  {
    ComputedAndStored run(d > 0 ? FloatImage(d) : SparseImage(-d));
    vtkDataSet* a = run.ComputedField();
    vtkDataSet* b = run.StoredField();
    auto* computed = ComputedDensityArray::SafeDownCast(a->GetPointData()->GetArray("Density"));
    ASSERT_NE(computed, nullptr);
    ASSERT_NE(computed->SupportCells(), nullptr) << d; // found by the draws by blocks' set-up
    // The same function bound by hand: no bits, the mask from the scalars.
    vtkNew<vtkImageData> bare;
    bare->CopyStructure(run.Image);
    vtkNew<ComputedDensityArray> unbound;
    vtkDataArray* scalars = run.Image->GetPointData()->GetArray("s");
    const metropolis::TransferFunction f( // Funnel()'s nodes
      { { 0.0, 0.0, 0.5, 0.0 }, { 0.4, 0.0, 0.5, 0.0 }, { 0.9, 1.0, 0.5, 0.0 } },
      true);
    unbound->Bind(scalars, metropolis::DensityField::InPlaceType::Float, f);
    unbound->SetName("Density");
    bare->GetPointData()->AddArray(unbound);
    ASSERT_EQ(unbound->SupportCells(), nullptr);
    for (int threads : { 1, 3 })
    {
      ExpectSameMask(a, b, threads, "the set-up's bits, " + std::to_string(d));
      ExpectSameMask(bare, b, threads, "from the scalars, " + std::to_string(d));
    }
  }
}
