// ITK translation unit: only ITK and the standard library (no Eigen, see vesselness.hpp).
// The reference implementation of the measure; detection uses vesselness_separable.cpp.
#include "imaging/vesselness.hpp"

#include <algorithm>

#include <itkHessianToObjectnessMeasureImageFilter.h>
#include <itkImage.h>
#include <itkImportImageFilter.h>
#include <itkMultiScaleHessianBasedMeasureImageFilter.h>
#include <itkSymmetricSecondRankTensor.h>

namespace evar::imaging {

std::vector<float> frangi_vesselness_itk(std::span<const float> pixels, int width, int height,
                                         double pitch_u_mm, double pitch_v_mm,
                                         const VesselnessParams& params) {
  using Image = itk::Image<float, 2>;
  using Hessian = itk::Image<itk::SymmetricSecondRankTensor<float, 2>, 2>;
  using Objectness = itk::HessianToObjectnessMeasureImageFilter<Hessian, Image>;
  using MultiScale = itk::MultiScaleHessianBasedMeasureImageFilter<Image, Hessian, Image>;

  detail::check_vesselness_args(pixels.size(), width, height, pitch_u_mm, pitch_v_mm, params);

  // Wrap the caller's buffer without copying: ITK reads it, never writes or frees it.
  auto importer = itk::ImportImageFilter<float, 2>::New();
  itk::ImportImageFilter<float, 2>::SizeType size;
  size[0] = static_cast<itk::SizeValueType>(width);
  size[1] = static_cast<itk::SizeValueType>(height);
  itk::ImportImageFilter<float, 2>::IndexType start;
  start.Fill(0);
  itk::ImportImageFilter<float, 2>::RegionType region;
  region.SetIndex(start);
  region.SetSize(size);
  importer->SetRegion(region);
  const double spacing[2] = {pitch_u_mm, pitch_v_mm};
  importer->SetSpacing(spacing);
  const double origin[2] = {0.0, 0.0};
  importer->SetOrigin(origin);
  importer->SetImportPointer(const_cast<float*>(pixels.data()), pixels.size(), false);

  auto objectness = Objectness::New();
  objectness->SetObjectDimension(1);  // lines in 2D
  objectness->SetBrightObject(false); // wires are dark
  objectness->SetAlpha(params.alpha);
  objectness->SetBeta(params.beta);
  objectness->SetGamma(params.gamma);
  objectness->SetScaleObjectnessMeasure(false);  // keep the measure in [0, 1]

  auto multiscale = MultiScale::New();
  multiscale->SetInput(importer->GetOutput());
  multiscale->SetHessianToMeasureFilter(objectness);
  multiscale->SetSigmaMinimum(params.sigma_min_mm);
  multiscale->SetSigmaMaximum(params.sigma_max_mm);
  multiscale->SetNumberOfSigmaSteps(static_cast<unsigned>(params.sigma_steps));
  multiscale->SetSigmaStepMethodToLogarithmic();
  multiscale->SetNonNegativeHessianBasedMeasure(true);
  multiscale->Update();

  const Image* out = multiscale->GetOutput();
  const float* buffer = out->GetBufferPointer();
  return std::vector<float>(buffer, buffer + pixels.size());
}

}  // namespace evar::imaging
