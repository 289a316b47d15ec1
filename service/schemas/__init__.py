"""Request and response shapes of the HTTP contract (API.md), as pydantic-validated types:
the requests (:mod:`.requests`, generated from drcore's input table), the envelopes' own rules
(:mod:`.rules`) and the responses (:mod:`.responses`, for the OpenAPI document; drcore's
report types)."""

from drcore.report.types import Complex as Complex
from drcore.report.types import Components as Components
from drcore.report.types import CoupledMode as CoupledMode
from drcore.report.types import DutchRollLevel as DutchRollLevel
from drcore.report.types import EigenComponent as EigenComponent
from drcore.report.types import ErrorVsExact as ErrorVsExact
from drcore.report.types import HQRequirement as HQRequirement
from drcore.report.types import InertiaAxes as InertiaAxes
from drcore.report.types import ModeResult as ModeResult
from drcore.report.types import NeutralModes as NeutralModes
from drcore.report.types import OtherMode as OtherMode
from drcore.report.types import OtherModes as OtherModes
from drcore.report.types import Ratios as Ratios
from drcore.report.types import RollLevel as RollLevel
from drcore.report.types import RollSpiralLevel as RollSpiralLevel
from drcore.report.types import SingleMode as SingleMode
from drcore.report.types import SpiralLevel as SpiralLevel
from service.schemas.design import Boundary as Boundary
from service.schemas.design import BoundaryEntry as BoundaryEntry
from service.schemas.design import MethodBoundaries as MethodBoundaries
from service.schemas.design import RequirementsRequest as RequirementsRequest
from service.schemas.design import RequirementsResult as RequirementsResult
from service.schemas.design import SmallestChange as SmallestChange
from service.schemas.requests import AVL_ALIASES as AVL_ALIASES
from service.schemas.requests import DEFAULT_METHODS as DEFAULT_METHODS
from service.schemas.requests import Aircraft as Aircraft
from service.schemas.requests import BatchRequest as BatchRequest
from service.schemas.requests import Columns as Columns
from service.schemas.requests import Derivatives as Derivatives
from service.schemas.requests import DutchRollRequest as DutchRollRequest
from service.schemas.requests import FieldName as FieldName
from service.schemas.requests import HandlingQualitiesRequest as HandlingQualitiesRequest
from service.schemas.requests import InertiaAxesChoice as InertiaAxesChoice
from service.schemas.requests import Method as Method
from service.schemas.requests import ModeShapeRequest as ModeShapeRequest
from service.schemas.requests import PictureFormat as PictureFormat
from service.schemas.requests import ResponseInitial as ResponseInitial
from service.schemas.requests import ResponseInput as ResponseInput
from service.schemas.requests import ResponseRequest as ResponseRequest
from service.schemas.requests import SensitivityParameter as SensitivityParameter
from service.schemas.requests import SensitivityRequest as SensitivityRequest
from service.schemas.requests import SweepParameter as SweepParameter
from service.schemas.requests import SweepRange as SweepRange
from service.schemas.requests import SweepRequest as SweepRequest
from service.schemas.requests import (
    TransferFunctionsColumnsRequest as TransferFunctionsColumnsRequest,
)
from service.schemas.requests import TransferFunctionsRequest as TransferFunctionsRequest
from service.schemas.requests import Units as Units
from service.schemas.requests import batch_readers as batch_readers
from service.schemas.responses import BatchItemError as BatchItemError
from service.schemas.responses import BatchResponse as BatchResponse
from service.schemas.responses import ColumnsResponse as ColumnsResponse
from service.schemas.responses import ComplexColumn as ComplexColumn
from service.schemas.responses import ComplexRows as ComplexRows
from service.schemas.responses import DutchRollReport as DutchRollReport
from service.schemas.responses import ExactColumns as ExactColumns
from service.schemas.responses import Example as Example
from service.schemas.responses import ExampleList as ExampleList
from service.schemas.responses import FreeResponse as FreeResponse
from service.schemas.responses import FullColumns as FullColumns
from service.schemas.responses import HandlingQualities as HandlingQualities
from service.schemas.responses import Health as Health
from service.schemas.responses import ImprovedColumns as ImprovedColumns
from service.schemas.responses import MethodColumns as MethodColumns
from service.schemas.responses import ModeShape as ModeShape
from service.schemas.responses import OtherModeColumns as OtherModeColumns
from service.schemas.responses import PartialModeResult as PartialModeResult
from service.schemas.responses import PartialReport as PartialReport
from service.schemas.responses import Phasor as Phasor
from service.schemas.responses import Problem as Problem
from service.schemas.responses import ProblemError as ProblemError
from service.schemas.responses import RatioColumns as RatioColumns
from service.schemas.responses import Readiness as Readiness
from service.schemas.responses import ReportWarning as ReportWarning
from service.schemas.responses import ResponseInputEcho as ResponseInputEcho
from service.schemas.responses import RowError as RowError
from service.schemas.responses import SensitivityResult as SensitivityResult
from service.schemas.responses import SweepOtherModes as SweepOtherModes
from service.schemas.responses import SweepRatios as SweepRatios
from service.schemas.responses import SweepResult as SweepResult
from service.schemas.responses import SweepSeries as SweepSeries
from service.schemas.responses import SweepWarning as SweepWarning
from service.schemas.responses import TraditionalColumns as TraditionalColumns
from service.schemas.responses import TransferFunction as TransferFunction
from service.schemas.responses import TransferFunctionColumns as TransferFunctionColumns
from service.schemas.responses import TransferFunctions as TransferFunctions
from service.schemas.responses import (
    TransferFunctionsColumnsResult as TransferFunctionsColumnsResult,
)
from service.schemas.uncertainty import Distribution as Distribution
from service.schemas.uncertainty import DistributionKind as DistributionKind
from service.schemas.uncertainty import FirstOrder as FirstOrder
from service.schemas.uncertainty import FirstOrderColumns as FirstOrderColumns
from service.schemas.uncertainty import LevelIntervals as LevelIntervals
from service.schemas.uncertainty import LevelIntervalsColumns as LevelIntervalsColumns
from service.schemas.uncertainty import LevelProbabilities as LevelProbabilities
from service.schemas.uncertainty import LevelProbabilitiesColumns as LevelProbabilitiesColumns
from service.schemas.uncertainty import ModeUncertainty as ModeUncertainty
from service.schemas.uncertainty import ModeUncertaintyColumns as ModeUncertaintyColumns
from service.schemas.uncertainty import QuantityStatistics as QuantityStatistics
from service.schemas.uncertainty import QuantityStatisticsColumns as QuantityStatisticsColumns
from service.schemas.uncertainty import UncertainInput as UncertainInput
from service.schemas.uncertainty import UncertaintyColumnsRequest as UncertaintyColumnsRequest
from service.schemas.uncertainty import UncertaintyColumnsResult as UncertaintyColumnsResult
from service.schemas.uncertainty import UncertaintyMethod as UncertaintyMethod
from service.schemas.uncertainty import UncertaintyMethodColumns as UncertaintyMethodColumns
from service.schemas.uncertainty import UncertaintyMode as UncertaintyMode
from service.schemas.uncertainty import UncertaintyRequest as UncertaintyRequest
from service.schemas.uncertainty import UncertaintyResult as UncertaintyResult
from service.schemas.uncertainty import UncertaintyWarning as UncertaintyWarning
from service.schemas.yaw_damper import YawDamperClosedMode as YawDamperClosedMode
from service.schemas.yaw_damper import YawDamperColumns as YawDamperColumns
from service.schemas.yaw_damper import YawDamperColumnsRequest as YawDamperColumnsRequest
from service.schemas.yaw_damper import YawDamperColumnsResult as YawDamperColumnsResult
from service.schemas.yaw_damper import YawDamperDutchRoll as YawDamperDutchRoll
from service.schemas.yaw_damper import YawDamperLevels as YawDamperLevels
from service.schemas.yaw_damper import YawDamperLocus as YawDamperLocus
from service.schemas.yaw_damper import YawDamperModes as YawDamperModes
from service.schemas.yaw_damper import YawDamperRequest as YawDamperRequest
from service.schemas.yaw_damper import YawDamperResult as YawDamperResult
from service.schemas.yaw_damper import YawDamperTarget as YawDamperTarget

__all__ = [
    "DEFAULT_METHODS",
    "Aircraft",
    "BatchItemError",
    "BatchRequest",
    "BatchResponse",
    "Boundary",
    "BoundaryEntry",
    "Columns",
    "ColumnsResponse",
    "Complex",
    "ComplexColumn",
    "ComplexRows",
    "Components",
    "CoupledMode",
    "Derivatives",
    "Distribution",
    "DistributionKind",
    "DutchRollLevel",
    "DutchRollReport",
    "DutchRollRequest",
    "EigenComponent",
    "ErrorVsExact",
    "ExactColumns",
    "Example",
    "ExampleList",
    "FirstOrder",
    "FirstOrderColumns",
    "FreeResponse",
    "FullColumns",
    "HQRequirement",
    "HandlingQualities",
    "HandlingQualitiesRequest",
    "Health",
    "ImprovedColumns",
    "InertiaAxes",
    "InertiaAxesChoice",
    "LevelIntervals",
    "LevelIntervalsColumns",
    "LevelProbabilities",
    "LevelProbabilitiesColumns",
    "MethodBoundaries",
    "MethodColumns",
    "ModeResult",
    "ModeShape",
    "ModeShapeRequest",
    "ModeUncertainty",
    "ModeUncertaintyColumns",
    "NeutralModes",
    "OtherMode",
    "OtherModeColumns",
    "OtherModes",
    "PartialModeResult",
    "PartialReport",
    "Phasor",
    "PictureFormat",
    "Problem",
    "ProblemError",
    "QuantityStatistics",
    "QuantityStatisticsColumns",
    "RatioColumns",
    "Ratios",
    "Readiness",
    "ReportWarning",
    "RequirementsRequest",
    "RequirementsResult",
    "ResponseInitial",
    "ResponseInput",
    "ResponseInputEcho",
    "ResponseRequest",
    "RollLevel",
    "RollSpiralLevel",
    "RowError",
    "SensitivityParameter",
    "SensitivityRequest",
    "SensitivityResult",
    "SingleMode",
    "SmallestChange",
    "SpiralLevel",
    "SweepOtherModes",
    "SweepRange",
    "SweepRatios",
    "SweepRequest",
    "SweepResult",
    "SweepSeries",
    "SweepWarning",
    "TraditionalColumns",
    "TransferFunction",
    "TransferFunctionColumns",
    "TransferFunctions",
    "TransferFunctionsColumnsRequest",
    "TransferFunctionsColumnsResult",
    "TransferFunctionsRequest",
    "UncertainInput",
    "UncertaintyColumnsRequest",
    "UncertaintyColumnsResult",
    "UncertaintyMethod",
    "UncertaintyMethodColumns",
    "UncertaintyMode",
    "UncertaintyRequest",
    "UncertaintyResult",
    "UncertaintyWarning",
    "YawDamperClosedMode",
    "YawDamperColumns",
    "YawDamperColumnsRequest",
    "YawDamperColumnsResult",
    "YawDamperDutchRoll",
    "YawDamperLevels",
    "YawDamperLocus",
    "YawDamperModes",
    "YawDamperRequest",
    "YawDamperResult",
    "YawDamperTarget",
]
